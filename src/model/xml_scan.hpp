#pragma once
// A scan of XML text for how deeply its elements nest, without recursion: the XML parsers the
// model reads through (TinyXML for URDF, assimp's for COLLADA) recurse once per level and
// overflow the stack on deep nesting. Internal to src/model/.
#include <functional>
#include <string>
#include <string_view>

namespace foresight::xml_scan {

/// Walks the elements of `text` (the contents of `path`) in document order and calls
/// `on_element(name, line)` for each start tag, with its 1-based line. Throws InputError
/// `path:line: what` at the first element nested deeper than `max_depth` levels (the root is
/// level 1), on an element with more than `max_attributes` attributes, and for a document
/// type declaration with an internal subset (entity declarations, which neither parser
/// supports). It knows comments, CDATA sections, declarations, processing instructions,
/// quoted attribute values (which may hold '<' and '>'), self-closing tags and a UTF-8 byte
/// order mark; it does not check that the XML is well formed (the parser does, afterwards).
/// Where the parser would end a construct early (TinyXML ends a declaration at its first '>'),
/// the scan ends it there too, so that it never sees fewer tags than the parser.
void scan_elements(const std::string& path, std::string_view text, int max_depth,
                   int max_attributes,
                   const std::function<void(std::string_view name, long line)>& on_element);

}  // namespace foresight::xml_scan
