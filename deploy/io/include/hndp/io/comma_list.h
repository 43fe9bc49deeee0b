// Comma-separated flag values: "--sim-start 0,-0.78,0", "--tasks scoop,pour".
#pragma once

#include <string>
#include <vector>

namespace hndp::io {

// "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}. No trimming.
std::vector<std::string> SplitCommaList(const std::string& text);

// "0.1,-0.2,0.3" -> {0.1, -0.2, 0.3}. Throws hndp::InputError
// "<what>: item N ('x') is not a finite number" on an empty, partial,
// out-of-range or non-finite item.
std::vector<double> ParseNumberList(const std::string& text, const std::string& what);

}  // namespace hndp::io
