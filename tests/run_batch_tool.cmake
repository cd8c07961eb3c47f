# Runs hrik_batch end to end on targets it generated itself.
#   -DTOOL=hrik_batch -DMODEL=model.yaml -DOUT=dir -DMODE=solve|malformed [-DCONFIG=solver.yaml] [-DN=targets]
#   [-DINIT_NOISE=rad]: initial configurations within that of the targets' own (default: the tool's default)
# solve:     every generated target solved, one result line each, exit 0.
# plan:      a path the tool writes for ARM, planned with --plan-arm (below);
#            NO_POSE: a target line with every arm '-'.
# malformed: generated targets mixed with malformed lines: exit 1, stderr names
#            each malformed line, which gets a 'malformed' result, and the
#            good lines are still solved.
# threads:   generated targets with malformed lines among them, solved with
#            --threads 1, 3 and the default (every core), --no-times: the
#            results, the messages and the exit codes are byte for byte the same.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
if(NOT N)
  set(N 20)
endif()

set(noise_args)
if(DEFINED INIT_NOISE)
  set(noise_args --init-noise ${INIT_NOISE})
endif()
execute_process(COMMAND ${TOOL} --model ${MODEL} --make-targets ${N} --seed 5 ${noise_args} --out ${OUT}/generated.txt
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hrik_batch --make-targets failed with ${rc}: ${err}")
endif()
file(STRINGS ${OUT}/generated.txt generated REGEX "^[^#]")
list(LENGTH generated count)
if(NOT count EQUAL N)
  message(FATAL_ERROR "--make-targets ${N} wrote ${count} targets")
endif()

# Result lines (no '#') as a list; checks that line `number` has `status`.
function(expect_status results number status)
  foreach(r IN LISTS results)
    if(r MATCHES "^${number} ([a-z-]+) ")
      if(NOT CMAKE_MATCH_1 STREQUAL status)
        message(FATAL_ERROR "input line ${number}: status ${CMAKE_MATCH_1}, expected ${status}:\n${r}")
      endif()
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "no result for input line ${number}")
endfunction()

set(config_args)
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()

if(MODE STREQUAL "solve")
  execute_process(COMMAND ${TOOL} --model ${MODEL} ${config_args} --in ${OUT}/generated.txt --out ${OUT}/results.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  file(STRINGS ${OUT}/results.txt results REGEX "^[^#]")
  list(LENGTH results count)
  if(NOT count EQUAL N)
    message(FATAL_ERROR "${count} result lines for ${N} targets")
  endif()
  # The generated file has its comments on lines 1-2: targets from line 3.
  math(EXPR last "${N} + 2")
  foreach(line RANGE 3 ${last})
    expect_status("${results}" ${line} solved)
  endforeach()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hrik_batch exited with ${rc}, expected 0: ${err}")
  endif()
elseif(MODE STREQUAL "malformed")
  list(GET generated 0 t0)
  list(GET generated 1 t1)
  list(GET generated 2 t2)
  list(GET generated 3 t3)
  # One arm (iiwa14, lwr): 7 numbers per target, 7 joints after 'init'.
  set(lines
      "# a comment, then a blank line"
      ""
      "${t0}"
      "0.1 0.2 0.3"
      "${t1}"
      "0.4 abc 0.5 1 0 0 0"
      "0.4 0.1 nan 1 0 0 0"
      "0.4 0.1 0.5 1 1 0 0"
      "${t2}  # trailing comment"
      "${t3} init 0 0 0 0 0"
      "${t3} init 0.1 0.2 0.1 -0.5 0.1 0.3 0.1"
      "-")  # the arm inactive: the default configuration, held
  set(expect solved malformed solved malformed malformed malformed solved malformed solved solved)
  set(expect_lines 3 4 5 6 7 8 9 10 11 12)
  set(malformed_lines 4 6 7 8 10)
  file(WRITE ${OUT}/mixed.txt "")
  foreach(l IN LISTS lines)
    file(APPEND ${OUT}/mixed.txt "${l}\n")
  endforeach()
  execute_process(COMMAND ${TOOL} --model ${MODEL} ${config_args} --in ${OUT}/mixed.txt --out ${OUT}/results.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "hrik_batch exited with ${rc}, expected 1: ${err}")
  endif()
  foreach(line IN LISTS malformed_lines)
    string(FIND "${err}" "mixed.txt line ${line}: " at)
    if(at EQUAL -1)
      message(FATAL_ERROR "stderr does not name line ${line}:\n${err}")
    endif()
  endforeach()
  file(STRINGS ${OUT}/results.txt results REGEX "^[^#]")
  list(LENGTH results count)
  if(NOT count EQUAL 10)  # every non-blank, non-comment line
    message(FATAL_ERROR "${count} result lines, expected 10")
  endif()
  foreach(i RANGE 9)
    list(GET expect_lines ${i} line)
    list(GET expect ${i} status)
    expect_status("${results}" ${line} ${status})
  endforeach()
elseif(MODE STREQUAL "threads")
  # A malformed line every 97 targets, so messages and results interleave across chunks.
  file(WRITE ${OUT}/mixed.txt "")
  set(i 0)
  foreach(t IN LISTS generated)
    math(EXPR bad "${i} % 97")
    if(bad EQUAL 0)
      file(APPEND ${OUT}/mixed.txt "0.4 abc 0.5 1 0 0 0\n")
    endif()
    file(APPEND ${OUT}/mixed.txt "${t}\n")
    math(EXPR i "${i} + 1")
  endforeach()
  foreach(threads 1 3 default)
    set(threads_args --threads ${threads})
    if(threads STREQUAL "default")
      set(threads_args)
    endif()
    execute_process(COMMAND ${TOOL} --model ${MODEL} ${config_args} --in ${OUT}/mixed.txt --out ${OUT}/results_${threads}.txt
                            ${threads_args} --no-times
                    RESULT_VARIABLE rc_${threads} ERROR_FILE ${OUT}/errors_${threads}.txt)
  endforeach()
  if(NOT rc_1 EQUAL 1)  # the malformed lines
    message(FATAL_ERROR "hrik_batch --threads 1 exited with ${rc_1}, expected 1")
  endif()
  file(STRINGS ${OUT}/results_1.txt results REGEX "^[^#]")
  list(LENGTH results count)
  math(EXPR expected "${N} + (${N} + 96) / 97")
  if(NOT count EQUAL expected)
    message(FATAL_ERROR "${count} result lines, expected ${expected}")
  endif()
  file(STRINGS ${OUT}/results_1.txt solved REGEX "^[0-9]+ solved ")
  list(LENGTH solved count)
  if(count EQUAL 0)
    message(FATAL_ERROR "nothing solved: the comparison would say nothing")
  endif()
  foreach(threads 3 default)
    if(NOT rc_${threads} EQUAL rc_1)
      message(FATAL_ERROR "--threads ${threads} exited with ${rc_${threads}}, --threads 1 with ${rc_1}")
    endif()
    foreach(f results errors)
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/${f}_1.txt ${OUT}/${f}_${threads}.txt
                      RESULT_VARIABLE differ)
      if(NOT differ EQUAL 0)
        message(FATAL_ERROR "--threads ${threads}: ${f} differ from --threads 1 (${OUT}/${f}_*.txt)")
      endif()
    endforeach()
  endforeach()
elseif(MODE STREQUAL "plan")
  # A tame path the tool writes for the arm (ARM; without, every joint's for
  # the whole robot), planned at once: every target planned within the step
  # bound, exit 0. Then the same path with lines the plan cannot take
  # (malformed, '-' for a planned arm, a second 'init'): each reported by
  # line with a 'malformed' result, the rest still planned, exit 1.
  if(ARM)
    set(plan_args --plan-arm ${ARM})
    set(no_pose_reason "no pose for the planned arm")
  else()
    set(plan_args --plan)
    set(no_pose_reason "no pose for arm '")
  endif()
  execute_process(COMMAND ${TOOL} --model ${MODEL} --make-path 2 --seed 4 ${plan_args} --out ${OUT}/path.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hrik_batch --make-path failed with ${rc}: ${err}")
  endif()
  file(STRINGS ${OUT}/path.txt path REGEX "^[^#]")
  list(LENGTH path count)
  if(NOT count EQUAL 201)
    message(FATAL_ERROR "--make-path 2 wrote ${count} targets, expected 201")
  endif()
  execute_process(COMMAND ${TOOL} --model ${MODEL} ${plan_args} --in ${OUT}/path.txt --out ${OUT}/planned.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hrik_batch ${plan_args} exited with ${rc}, expected 0: ${err}")
  endif()
  # The input named as the output too: refused, the input left as it was.
  execute_process(COMMAND ${TOOL} --model ${MODEL} ${plan_args} --in ${OUT}/path.txt --out ${OUT}/path.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  file(STRINGS ${OUT}/path.txt kept REGEX "^[^#]")
  list(LENGTH kept kept_count)
  if(NOT rc EQUAL 2 OR NOT kept_count EQUAL 201 OR NOT err MATCHES "the output file is the input file")
    message(FATAL_ERROR "--in and --out the same file: exit ${rc}, ${kept_count} targets left: ${err}")
  endif()
  file(STRINGS ${OUT}/planned.txt results REGEX "^[^#]")
  file(STRINGS ${OUT}/planned.txt planned REGEX "^[0-9]+ solved ")
  list(LENGTH results count)
  list(LENGTH planned solved)
  if(NOT count EQUAL 201 OR NOT solved EQUAL 201)
    message(FATAL_ERROR "${count} result lines, ${solved} planned within the bound, expected 201 each")
  endif()
  list(GET path 0 first)
  list(GET path 1 second)
  list(GET path 2 third)
  list(GET path 3 fourth)
  list(GET path 4 fifth)
  string(REGEX MATCH " init .*" init_part "${first}")
  # The planned arm's pose out of a line ('-' for the others), and a line
  # with no arm posed (NO_POSE: one '-' per arm).
  string(REGEX REPLACE "^ *- *| *- *$" "" pose "${second}")
  set(bad_lines
      "0.4 abc 0.5 1 0 0 0"                      # malformed
      "${NO_POSE}"                               # no pose for a planned arm
      "${third}${init_part}")                    # 'init' after the first target
  set(bad_reasons "line 2: " "line 4: ${no_pose_reason}" "line 5: 'init' after the first target")
  set(other_arm "")
  if(ARM AND NOT NO_POSE STREQUAL "-")  # one of several arms planned: another arm given a pose
    set(other_arm "${pose} ${pose}\n")
    list(APPEND bad_reasons "line 7: a pose for arm")
  endif()
  list(GET bad_lines 0 bad0)
  list(GET bad_lines 1 bad1)
  list(GET bad_lines 2 bad2)
  file(WRITE ${OUT}/mixed.txt "${first}\n${bad0}\n${second}\n${bad1}\n${bad2}\n${fourth}\n${other_arm}${fifth}\n")
  execute_process(COMMAND ${TOOL} --model ${MODEL} ${plan_args} --in ${OUT}/mixed.txt --out ${OUT}/mixed_planned.txt
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "hrik_batch ${plan_args} on bad lines exited with ${rc}, expected 1: ${err}")
  endif()
  foreach(reason IN LISTS bad_reasons)
    string(FIND "${err}" "mixed.txt ${reason}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "stderr does not say '${reason}':\n${err}")
    endif()
  endforeach()
  file(STRINGS ${OUT}/mixed_planned.txt results REGEX "^[^#]")
  set(statuses solved malformed solved malformed malformed solved)
  if(other_arm)
    list(APPEND statuses malformed)
  endif()
  list(APPEND statuses solved)
  set(line 0)
  foreach(status IN LISTS statuses)
    math(EXPR line "${line} + 1")
    expect_status("${results}" ${line} ${status})
  endforeach()
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
