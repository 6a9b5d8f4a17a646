# libFuzzer harnesses (tests/fuzz/fuzz_*.c), built only with -DBC_FUZZ=ON and clang, in a
# build directory of their own (scripts/fuzz configures build/fuzz):
#   CC=clang cmake -S . -B build/fuzz -DBC_FUZZ=ON && cmake --build build/fuzz --target fuzz
# With BC_FUZZ on, every target of the project is compiled with the fuzzer's coverage
# instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer (UB is fatal, so that
# the fuzzer sees it), so that the library objects the harnesses link are the instrumented
# ones; the normal (gcc) build never reads past the option.
option(BC_FUZZ "Build the libFuzzer harnesses tests/fuzz/fuzz_*.c (needs clang)" OFF)

if(BC_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BC_FUZZ needs clang (libFuzzer): configure a separate build directory "
                        "with CC=clang, e.g. scripts/fuzz")
  endif()
  set(BC_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)

  # Targets defined before this file is included are instrumented here: the directory's
  # compile options only reach targets created after them.
  get_property(bc_fuzz_existing DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${bc_fuzz_existing})
    get_target_property(bc_fuzz_type ${t} TYPE)
    if(bc_fuzz_type MATCHES "^(OBJECT_LIBRARY|STATIC_LIBRARY|SHARED_LIBRARY|EXECUTABLE)$")
      target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link ${BC_FUZZ_SANITIZERS})
    endif()
    if(bc_fuzz_type MATCHES "^(SHARED_LIBRARY|EXECUTABLE)$")
      target_link_options(${t} PRIVATE -fsanitize=address,undefined)
    endif()
  endforeach()

  # Harnesses that reach into the command-line tool (its CSV table reader) link its objects.
  set(BC_FUZZ_APP_HARNESSES fuzz_csv)
  file(GLOB BC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_*.c)
  set(bc_fuzz_targets)
  foreach(src ${BC_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    if(name IN_LIST BC_FUZZ_APP_HARNESSES)
      add_executable(${name} ${src} $<TARGET_OBJECTS:bc_app_objects>)
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/app ${CMAKE_SOURCE_DIR}/tests)
      target_link_libraries(${name} PRIVATE PkgConfig::CMARK)
    else()
      add_executable(${name} ${src})
    endif()
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests/fuzz)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${BC_FUZZ_SANITIZERS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE bubblecast_static)
    list(APPEND bc_fuzz_targets ${name})
  endforeach()
  add_custom_target(fuzz DEPENDS ${bc_fuzz_targets})
endif()
