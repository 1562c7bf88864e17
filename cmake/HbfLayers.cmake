# The layers of hbf (docs/architecture.md, "Libraries"), enforced by the
# build: a library of a lower layer may not link a library of a higher one,
# and the algorithm libraries may not link LCM at all. Checked when the
# project is configured, over each library's whole link closure; a
# violation stops the configuration with a message naming both.
#
# hbf_check_layers() is called once every library is defined.

# Layer of each library: 0 base, 1 algorithms, 2 protocol, 3 processes.
set(HBF_LAYER_hbf_base 0)
set(HBF_LAYER_hbf_envs 1)
set(HBF_LAYER_hbf_learner 1)
set(HBF_LAYER_hbf_arbiter 1)
set(HBF_LAYER_hbf_experiment 2)
set(HBF_LAYER_hbf_run_config 2)
set(HBF_LAYER_hbf_protocol 2)
set(HBF_LAYER_hbf_joined_run 2)
set(HBF_LAYER_hbf_run 2)
set(HBF_LAYER_hbf_resume 2)
set(HBF_LAYER_hbf_monitor 2)
set(HBF_LAYER_hbf_plant_spec 2)
set(HBF_LAYER_hbf_sim_process 3)
set(HBF_LAYER_hbf_learner_process 3)
set(HBF_LAYER_hbf_arbiter_process 3)
set(HBF_LAYER_hbf_single_trainer 3)
set(HBF_LAYER_hbf_actor_inspection 3)
set(HBF_LAYER_hbf_openloop 3)
set(HBF_LAYER_hbf_arbiter_offline 3)
set(HBF_LAYER_hbf_top_process 3)
set(HBF_LAYER_hbf_external_plant 3)
set(HBF_LAYER_hbf_plant 3)
# Libraries that bring LCM in.
set(HBF_LCM_LIBRARIES lcm::lcm hbf_bus hbf_lcmtypes)

# Collects the link closure of `target` into `out`.
function(_hbf_link_closure target out)
  set(seen)
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(libs ${t} LINK_LIBRARIES)
    get_target_property(ilibs ${t} INTERFACE_LINK_LIBRARIES)
    foreach(l IN LISTS libs ilibs)
      if(l AND NOT l MATCHES "NOTFOUND$" AND NOT l MATCHES "^\\$<")
        list(APPEND todo ${l})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen ${target})
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

function(hbf_check_layers)
  foreach(lib hbf_base hbf_envs hbf_learner hbf_arbiter hbf_experiment
          hbf_run_config hbf_protocol hbf_joined_run hbf_run hbf_resume
          hbf_sim_process
          hbf_learner_process hbf_arbiter_process hbf_single_trainer
          hbf_openloop hbf_arbiter_offline hbf_monitor hbf_top_process
          hbf_actor_inspection)
    _hbf_link_closure(${lib} closure)
    foreach(dep IN LISTS closure)
      if(DEFINED HBF_LAYER_${dep} AND
         HBF_LAYER_${dep} GREATER HBF_LAYER_${lib})
        message(FATAL_ERROR "layering: ${lib} (layer ${HBF_LAYER_${lib}}) "
                "links ${dep} (layer ${HBF_LAYER_${dep}}); see "
                "docs/architecture.md")
      endif()
      if(HBF_LAYER_${lib} LESS_EQUAL 1 AND dep IN_LIST HBF_LCM_LIBRARIES)
        message(FATAL_ERROR "layering: ${lib} is an algorithm library but "
                "links ${dep}: algorithms do not know LCM")
      endif()
    endforeach()
  endforeach()
endfunction()
