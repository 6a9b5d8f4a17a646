# The studio (bubblecast serve) as a person uses it: its page in headless Chromium through
# chromium-driver, the sliders moved, the numbers shown against the CLI's, the 400s, the
# loopback default, a screenshot kept (build/.../studio_browser/*.png) (tests/studio_browser.py).
# Exit 77 is a skip (a tool without serve). Not under the sanitizers, as report_browser.
if(NOT BC_SANITIZE)
  add_test(NAME studio_browser COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/studio_browser.py
           $<TARGET_FILE:bubblecast> ${CMAKE_BINARY_DIR}/studio_browser)
  set_tests_properties(studio_browser PROPERTIES ENVIRONMENT "BC_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
                       SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
