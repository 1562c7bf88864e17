#pragma once

#include <boost/program_options.hpp>

namespace hbf {

/// Parses a program's command line with `description` into `vm` (may be
/// null when the options write into their variables). Returns false when
/// --help was asked: the help is then printed on stdout, and the program
/// exits 0 without checking required options. A bad or incomplete option
/// is a ConfigError naming it ("command line: ...", exit 2).
bool ParseCommandLine(
    int argc, const char* const* argv,
    const boost::program_options::options_description& description,
    boost::program_options::variables_map* vm = nullptr);

}  // namespace hbf
