#pragma once

#include <memory>
#include <string>

#include "common/lcm_url.h"

namespace boost::program_options {
class options_description;
}  // namespace boost::program_options

namespace hbf {

class LcmBus;

/// How a program reaches a run's bus: the options every hbf program that
/// talks LCM shares (--lcm-url, --key-file, --insecure, --recv-buf-size;
/// docs/running.md, docs/security.md), in one place.
struct BusParams {
  std::string lcm_url = kDefaultLcmUrl;  // must match the sim's
  std::string key_file;   // the run key ("" = none; docs/security.md)
  bool insecure = false;  // ttl=1 without a key, explicitly
  // udpm receive buffer asked for, bytes (0 = the kernel's default).
  int recv_buf_size = kDefaultReceiveBufferBytes;
};

/// Adds the bus options to `description`, writing into `params`: --lcm-url
/// (`url_help` says what it is to the program), --key-file, --insecure and,
/// with `receive_buffer`, --recv-buf-size.
void AddBusOptions(boost::program_options::options_description* description,
                   BusParams* params, const std::string& url_help,
                   bool receive_buffer = true);

/// Checks the URL and the run-key policy before anything starts (a bad
/// URL, an unreadable key file, ttl=1 without a key): std::invalid_argument
/// naming the problem, exit 2 (RunMain).
void CheckBusParams(const BusParams& params);

/// The bus of `params`: an LcmBus on the URL with its receive buffer, its
/// traffic authenticated with the run key (ConfigureRunKey; `who`, e.g.
/// "[learner 3]", names the process in the warning of --insecure).
std::unique_ptr<LcmBus> OpenBus(const BusParams& params,
                                const std::string& who);

}  // namespace hbf
