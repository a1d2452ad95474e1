// The scan of XML nesting (see xml_scan.hpp).
#include "model/xml_scan.hpp"

#include <algorithm>

#include "foresight/core/error.hpp"

namespace foresight::xml_scan {
namespace {

/// A forward-only reader of the text that counts the lines it passes.
class XmlCursor {
 public:
  explicit XmlCursor(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") at_ = 3;  // UTF-8 byte order mark
  }
  bool done() const { return at_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const {
    return at_ + ahead < text_.size() ? text_[at_ + ahead] : '\0';
  }
  bool starts_with(std::string_view s) const { return text_.substr(at_, s.size()) == s; }
  long line() const { return line_; }
  /// Moves on by one character.
  void step() {
    if (text_[at_] == '\n') ++line_;
    ++at_;
  }
  /// Moves to just past the next `end`, or to the end of the text; whether `end` was found.
  bool skip_past(std::string_view end) {
    const std::size_t found = text_.find(end, at_);
    const std::size_t stop = found == std::string_view::npos ? text_.size() : found + end.size();
    move_to(stop);
    return found != std::string_view::npos;
  }
  /// Moves to the next '<' (or the end of the text).
  void skip_to_tag() { move_to(std::min(text_.find('<', at_), text_.size())); }
  /// The text from here up to (not including) the next `end`, or to the end.
  std::string_view until(char end) const {
    const std::size_t found = text_.find(end, at_);
    return text_.substr(at_, found == std::string_view::npos ? found : found - at_);
  }

 private:
  void move_to(std::size_t stop) {
    line_ += std::count(text_.begin() + static_cast<std::ptrdiff_t>(at_),
                        text_.begin() + static_cast<std::ptrdiff_t>(stop), '\n');
    at_ = stop;
  }

  std::string_view text_;
  std::size_t at_ = 0;
  long line_ = 1;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// Reads a start tag from its '<' to its '>' (quoted values may hold either); whether it
/// closes itself ("/>"). Throws for more than `max_attributes` attributes.
bool read_start_tag(const std::string& path, XmlCursor& c, long line, int max_attributes) {
  int attributes = 0;
  char last = '\0';
  while (!c.done()) {
    const char ch = c.peek();
    if (ch == '"' || ch == '\'') {
      c.step();
      if (!c.skip_past(std::string_view(&ch, 1))) return false;  // unterminated: the parser says
      last = ch;
      continue;
    }
    if (ch == '<') return false;  // malformed; scanned on as the next tag
    if (ch == '=' && ++attributes > max_attributes) {
      throw InputError::at_line(
          path, line,
          "an element with more than " + std::to_string(max_attributes) + " attributes");
    }
    c.step();
    if (ch == '>') return last == '/';
    last = ch;
  }
  return false;
}

}  // namespace

void scan_elements(const std::string& path, std::string_view text, int max_depth,
                   int max_attributes,
                   const std::function<void(std::string_view name, long line)>& on_element) {
  XmlCursor c(text);
  int depth = 0;
  while (true) {
    c.skip_to_tag();
    if (c.done()) return;
    // An unterminated comment or CDATA section ends the scan: the XML parser refuses it.
    if (c.starts_with("<!--")) {
      if (!c.skip_past("-->")) return;
    } else if (c.starts_with("<![CDATA[")) {
      if (!c.skip_past("]]>")) return;
    } else if (c.starts_with("<!DOCTYPE") || c.starts_with("<!doctype")) {
      if (c.until('>').find('[') != std::string_view::npos) {
        throw InputError::at_line(path, c.line(),
                                  "a document type declaration with an internal subset "
                                  "(entity declarations) is not supported");
      }
      c.skip_past(">");
    } else if (c.peek(1) == '!' || c.peek(1) == '?') {
      // Declarations and processing instructions end, for TinyXML, at the first '>'; ending
      // them there can only show more of the text as tags, never hide one.
      c.skip_past(">");
    } else if (c.peek(1) == '/') {
      depth = std::max(0, depth - 1);
      c.skip_past(">");
    } else {
      const long line = c.line();
      c.step();
      std::string name;
      while (!c.done() && !is_space(c.peek()) && c.peek() != '/' && c.peek() != '>' &&
             c.peek() != '<' && name.size() < 64) {
        name.push_back(c.peek());
        c.step();
      }
      on_element(name, line);
      if (++depth > max_depth) {
        throw InputError::at_line(
            path, line, "elements nested deeper than " + std::to_string(max_depth) + " levels");
      }
      if (read_start_tag(path, c, line, max_attributes)) --depth;
    }
  }
}

}  // namespace foresight::xml_scan
