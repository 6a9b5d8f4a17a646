# valgrind's memcheck over the tool's main flows: CTest cases with the label "valgrind"
# (tests/valgrind/flows.sh), small inputs, a few seconds each. Off by default so the
# README's `ctest` stays fast; CI runs them apart (.ci/valgrind):
#   cmake -B build/valgrind -DBC_VALGRIND=ON && ctest --test-dir build/valgrind -L valgrind
# Not under the sanitizers: valgrind does not run an AddressSanitizer build.
option(BC_VALGRIND "Register the valgrind memcheck tests (label valgrind)" OFF)

if(BC_VALGRIND)
  find_program(BC_VALGRIND_EXECUTABLE valgrind)
  if(BC_SANITIZE)
    message(WARNING "BC_VALGRIND: not with BC_SANITIZE (valgrind cannot run a sanitized build); no valgrind tests")
  elseif(NOT BC_VALGRIND_EXECUTABLE)
    message(WARNING "BC_VALGRIND: valgrind not found; no valgrind tests")
  else()
    set(BC_VALGRIND_FLOWS cast bend_fem rod_hang rod_motion design_mc run validate fit_rheology)
    foreach(flow ${BC_VALGRIND_FLOWS})
      add_test(NAME valgrind_${flow}
               COMMAND bash ${CMAKE_SOURCE_DIR}/tests/valgrind/flows.sh $<TARGET_FILE:bubblecast> ${flow})
      set_tests_properties(valgrind_${flow} PROPERTIES LABELS valgrind TIMEOUT 300
        ENVIRONMENT "VALGRIND=${BC_VALGRIND_EXECUTABLE}")
    endforeach()

    # The harness itself: on a program with a known leak and an uninitialised read it
    # must report the 4096 bytes and fail.
    # -O0: the optimiser would otherwise drop the lost block and the read the probe is for.
    add_executable(valgrind_leak_probe ${CMAKE_SOURCE_DIR}/tests/valgrind/leak_probe.c)
    target_compile_options(valgrind_leak_probe PRIVATE -O0 -Wno-uninitialized -Wno-maybe-uninitialized)
    add_test(NAME valgrind_harness
             COMMAND bash ${CMAKE_SOURCE_DIR}/tests/valgrind/flows.sh $<TARGET_FILE:valgrind_leak_probe> probe)
    set_tests_properties(valgrind_harness PROPERTIES LABELS valgrind TIMEOUT 120
      ENVIRONMENT "VALGRIND=${BC_VALGRIND_EXECUTABLE}"
      PASS_REGULAR_EXPRESSION "valgrind: probe runs=1 errors=2 definitely_lost=4096 [^\n]* FAIL")
  endif()
endif()
