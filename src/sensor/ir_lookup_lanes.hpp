#pragma once
// The lookup table's sample (foresight/sensor/ir_lookup.hpp) for N distances at once, one per
// rollout lane (core/lanes.hpp): each lane's reading and noise half-width are, bit for bit,
// what IrLookupTable::sample gives for its distance.
#include "core/lanes.hpp"
#include "foresight/sensor/ir_lookup.hpp"

namespace foresight {

/// IrLookupTable::sample of an evenly spaced table (`table.segments` not null) in every lane.
template <int N>
inline void sample_lanes(const IrLookupTable::EvenSegments& table, const Lanes<N>& d_m,
                         Lanes<N>& reading, Lanes<N>& noise_amplitude) {
  using L = Lanes<N>;
  // The index clamped to the table (a NaN to its start), the segment and the fraction into it.
  const L x = minimum(maximum((d_m - L(table.first_m)) * L(table.inverse_step_per_m), L(0.0)),
                      L(table.last_index));
  const L k = minimum(truncate(x), L(double(table.last_segment)));
  const L f = x - k;
  L segment[4];
  table_row4(table.segments, k, segment);
  reading = segment[0] + f * segment[1];
  noise_amplitude = segment[2] + f * segment[3];
}

}  // namespace foresight
