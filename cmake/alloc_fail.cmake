# tests/test_alloc_fail_cli.c runs the tool's commands in-process under a failing allocator
# (tests/in_process.h): it links the commands' objects besides the library. Include after the loop
# that makes one executable per tests/test_*.c.
if(TARGET test_alloc_fail_cli)
  target_link_libraries(test_alloc_fail_cli PRIVATE bc_app_objects)
  target_include_directories(test_alloc_fail_cli PRIVATE ${CMAKE_SOURCE_DIR}/app)
endif()
