// The sin/cos ROM's configuration (configs/default.yaml `rom`): what its words hold and how the
// lanes reach it.
#pragma once

namespace raycross {

enum class RomValues { ideal, table };  // exact sin/cos, or a quantised table

struct RomConfig {
  RomValues values = RomValues::ideal;
  int entries = 4096;      // table entries over the full circle (table only)
  int word_frac_bits = 0;  // fractional bits of a table word; 0 keeps full double (table only)
  int latency = 1;         // cycles from a read's grant to its data
  int ports = 3;           // reads granted per cycle, shared by all lanes; 0: private ROMs
  bool linear = false;     // table only: interpolate between the two nearest nodes
};

}  // namespace raycross
