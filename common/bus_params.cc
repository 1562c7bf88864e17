#include "common/bus_params.h"

#include <boost/program_options.hpp>

#include "common/lcm_bus.h"
#include "common/run_key_policy.h"

namespace hbf {

namespace po = boost::program_options;

void AddBusOptions(po::options_description* description, BusParams* params,
                   const std::string& url_help, bool receive_buffer) {
  description->add_options()(
      "lcm-url",
      po::value<std::string>(&params->lcm_url)->default_value(params->lcm_url),
      url_help.c_str())(
      "key-file", po::value<std::string>(&params->key_file),
      "run key file (hbf-keygen FILE; required for ttl=1 unless --insecure)")(
      "insecure", po::bool_switch(&params->insecure),
      "run a ttl=1 URL without a key (isolated networks only; warns)");
  if (receive_buffer) {
    description->add_options()(
        "recv-buf-size",
        po::value<int>(&params->recv_buf_size)
            ->default_value(params->recv_buf_size),
        "udpm receive buffer asked for, bytes (0 = the kernel's default)");
  }
}

void CheckBusParams(const BusParams& params) {
  ValidateLcmUrl(params.lcm_url);
  ResolveRunKey(params.lcm_url, params.key_file, params.insecure);
}

std::unique_ptr<LcmBus> OpenBus(const BusParams& params,
                                const std::string& who) {
  auto bus = std::make_unique<LcmBus>(params.lcm_url, params.recv_buf_size);
  ConfigureRunKey(bus.get(), params.key_file, params.insecure, who);
  return bus;
}

}  // namespace hbf
