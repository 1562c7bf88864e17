#include "common/positional_command_line.h"

#include "common/number_parse.h"

namespace hbf {

namespace po = boost::program_options;

po::variables_map ParsePositionalCommandLine(
    int argc, const char* const* argv, const po::options_description& visible,
    std::string* positional) {
  po::options_description hidden;
  hidden.add_options()("positional", po::value<std::string>(positional));
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description order;
  order.add("positional", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv)
                  .options(all)
                  .positional(order)
                  .run(),
              vm);
    if (vm.count("help") == 0) po::notify(vm);
  } catch (const po::error& e) {
    throw ConfigError(std::string("command line: ") + e.what());
  }
  return vm;
}

}  // namespace hbf
