#pragma once
// The check of a JSON string, boolean or null met by simdjson's On-Demand API, shared by the
// fast path (ondemand_image_reader.cpp) and the error locator (vg_reader.cpp). Numbers are left
// to the caller: the fast path checks their grammar, the locator converts them as the DOM does.
#include <simdjson.h>

#include <string_view>

namespace gnnav::dataset {

// True when `v`, of type `t` (a string, a boolean or null), is well formed; false for any other
// type.
inline bool valid_string_or_literal(simdjson::ondemand::value v, simdjson::ondemand::json_type t) {
  namespace od = simdjson::ondemand;
  switch (t) {
    case od::json_type::string: {
      std::string_view s;
      return !v.get_string().get(s);
    }
    case od::json_type::boolean: {
      bool b;
      return !v.get_bool().get(b);
    }
    case od::json_type::null: {
      bool is_null = false;
      return !v.is_null().get(is_null) && is_null;
    }
    default: return false;
  }
}

}  // namespace gnnav::dataset
