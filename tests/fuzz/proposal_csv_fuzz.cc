// Fuzz target proposal_csv: the proposals CSV reader of hbf-arbiter-offline
// (arbiter/proposal_csv_reader.h): CountCsvMembers() over the whole file,
// then ProposalCsvReader step by step, as ReplayProposalCsv reads it.
//
// Checked: bad input ends in std::runtime_error or std::invalid_argument;
// every step read has the reader's shape.
#include <stdexcept>
#include <string>

#include "arbiter/proposal_csv_reader.h"
#include "common/channels.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 16)) return 0;
  const std::string path = hbf::fuzz::InputFile(data, size, ".csv");
  try {
    const int members = hbf::CountCsvMembers(path);
    if (members < 1 || members > hbf::kMaxMembers) {
      hbf::fuzz::Finding("CountCsvMembers returned " + std::to_string(members));
    }
    hbf::ProposalCsvReader reader(path, members);
    hbf::RecordedStep step;
    while (reader.Next(&step)) {
      if (step.proposals.rows() != members ||
          step.proposals.cols() != reader.action_dim() ||
          static_cast<int>(step.status.size()) != members) {
        hbf::fuzz::Finding("a step of the wrong shape");
      }
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
