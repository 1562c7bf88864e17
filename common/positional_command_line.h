#pragma once

#include <string>

#include <boost/program_options.hpp>

namespace hbf {

/// Parses a tool's command line: the options of `visible` and one
/// positional argument (a file or folder) into *positional. A bad or
/// incomplete option is a ConfigError naming it ("command line: ..."); the
/// caller checks --help in the result before it relies on *positional.
boost::program_options::variables_map ParsePositionalCommandLine(
    int argc, const char* const* argv,
    const boost::program_options::options_description& visible,
    std::string* positional);

}  // namespace hbf
