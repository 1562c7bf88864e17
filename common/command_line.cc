#include "common/command_line.h"

#include <iostream>
#include <string>

#include "common/number_parse.h"

namespace hbf {

namespace po = boost::program_options;

bool ParseCommandLine(int argc, const char* const* argv,
                      const po::options_description& description,
                      po::variables_map* vm) {
  po::variables_map local;
  po::variables_map& parsed = vm != nullptr ? *vm : local;
  try {
    po::store(po::parse_command_line(argc, argv, description), parsed);
    if (parsed.count("help") != 0) {
      std::cout << description;
      return false;
    }
    po::notify(parsed);
  } catch (const po::error& e) {
    throw ConfigError(std::string("command line: ") + e.what());
  }
  return true;
}

}  // namespace hbf
