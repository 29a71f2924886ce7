// Command-line value parsing shared by the commands; every failure is an InputError that says
// which flag, what it takes and what it got.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace lobatto {

std::pair<std::string, std::string> key_value(const std::string& flag, const std::string& s);
double positive_number(const std::string& flag, const std::string& v);
int positive_integer(const std::string& flag, const std::string& v);
int thread_count(const std::string& flag, const std::string& v);  // 0: one per hardware thread
// --segments N[,N...]: positive integers separated by commas (solve and sweep).
std::vector<int> parse_segments(const std::string& s);

}  // namespace lobatto
