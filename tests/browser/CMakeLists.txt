# The browser view in headless chromium (WebDriver over HTTP to chromedriver), against
# rigd on the emulated instruments. Python standard library only. Exit 77 (chromium
# missing) is a skip, and a failure under RIG_REQUIRE_ALL=1 (the script decides).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND AND TARGET rigd AND TARGET rig AND TARGET rig-emulate)
  add_test(NAME Browser.RigPageRunsAndAbortsATrial
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py ${CMAKE_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/artefacts)
  set_tests_properties(Browser.RigPageRunsAndAbortsATrial PROPERTIES LABELS "browser;e2e" TIMEOUT 180 SKIP_RETURN_CODE 77)
  add_test(NAME Web.HostileHttpIsRefused
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_http_test.py ${CMAKE_BINARY_DIR}/tools)
  set_tests_properties(Web.HostileHttpIsRefused PROPERTIES LABELS e2e TIMEOUT 120)
endif()
