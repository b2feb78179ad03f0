// The commands, each run with the arguments after its name; each returns the
// exit status (args.h: Exit).
#pragma once

#include <string>
#include <vector>

namespace lanterne::app {

int run_play(const std::vector<std::string>& argv);
int run_capture(const std::vector<std::string>& argv);
int run_check(const std::vector<std::string>& argv);
int run_bench(const std::vector<std::string>& argv);
int run_reference(const std::vector<std::string>& argv);
int run_compare(const std::vector<std::string>& argv);
int run_merge_reports(const std::vector<std::string>& argv);
int run_schema(const std::vector<std::string>& argv);

} // namespace lanterne::app
