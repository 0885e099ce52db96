# Tests of the labelling tool (docs/labelling.md): its library (import, order, store, requests,
# and the HTTP API end to end over loopback) and the page in a real headless Chromium.
if(NOT TARGET vqgrasp_labelling)
  return()
endif()
vqg_add_test(test_label SOURCES test_image_import.cpp test_label_order.cpp test_label_http.cpp
             LIBS vqgrasp::labelling vqgrasp::vqgrasp opencv_imgcodecs
                  nlohmann_json::nlohmann_json vqgrasp_httplib)

# The page in Debian's chromium through chromedriver and python3-selenium (Debian's python, not
# one first on PATH): draws a rectangle, accepts a proposal, checks the files. Needs the real
# Cornell samples; exit status 77 (skipped) without them or without the browser.
if(TARGET vqgrasp_label AND TARGET cornell_info)
  add_test(NAME label.browser
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py"
                   --tool $<TARGET_FILE:vqgrasp_label> --cornell-info $<TARGET_FILE:cornell_info>
                   --cornell "${VQG_SHARED_DATA_DIR}/cornell/01"
                   --checkpoint "${VQG_FIXTURE_DIR}/models/ggcnn2_checkpoint.safetensors")
  set_tests_properties(label.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
