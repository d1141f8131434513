// Small helpers shared by the measuring tools (render --json, report).
#pragma once

#include <string>
#include <vector>

namespace scanshade::sim {

// The median of the values (0 for none): how every time per frame is quoted.
double median(std::vector<double> values);

// A string as the inside of a JSON string literal.
std::string json_escape(const std::string& s);

}  // namespace scanshade::sim
