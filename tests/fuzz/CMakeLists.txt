# Fuzz targets of every path that reads outside input (docs/security.md,
# "Fuzzed inputs"). Each <target>_fuzz.cc defines LLVMFuzzerTestOneInput.
#
# * Every build: fuzz_replay_<target> feeds the committed corpus
#   (corpus/<target>/: seeds and regression inputs) to the entry point once,
#   as the ctest fuzz_corpus_<target>.
# * -DHBF_FUZZ=ON with clang: fuzz_<target>, the libFuzzer binary, with
#   AddressSanitizer and UndefinedBehaviorSanitizer (tests/fuzz/fuzz.sh
#   builds and runs them).
# * fuzz_bus_seeds writes the seeds of bus_receive (bus_seeds_main.cc): run
#   it when a message type is added.
set(HBF_FUZZ_TARGETS auth_verify bus_receive checkpoint lcm_log proposal_csv
    settings)
set(HBF_FUZZ_LIBS_auth_verify hbf_bus)
set(HBF_FUZZ_LIBS_bus_receive hbf_bus hbf_lcmtypes)
set(HBF_FUZZ_LIBS_checkpoint hbf_learner)
set(HBF_FUZZ_LIBS_lcm_log hbf_arbiter_offline)
set(HBF_FUZZ_LIBS_proposal_csv hbf_arbiter_offline)
set(HBF_FUZZ_LIBS_settings hbf_run_config)

foreach(target IN LISTS HBF_FUZZ_TARGETS)
  add_executable(fuzz_replay_${target} ${target}_fuzz.cc replay_main.cc
                 fuzz_support.cc)
  target_link_libraries(fuzz_replay_${target} PRIVATE
                        ${HBF_FUZZ_LIBS_${target}})
  add_test(NAME fuzz_corpus_${target}
           COMMAND fuzz_replay_${target}
                   "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  set_tests_properties(fuzz_corpus_${target} PROPERTIES TIMEOUT 60
                       LABELS fuzz)
  if(HBF_FUZZ)
    add_executable(fuzz_${target} ${target}_fuzz.cc fuzz_support.cc)
    target_link_libraries(fuzz_${target} PRIVATE ${HBF_FUZZ_LIBS_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

add_executable(fuzz_bus_seeds bus_seeds_main.cc)
target_link_libraries(fuzz_bus_seeds PRIVATE hbf_base hbf_lcmtypes)
