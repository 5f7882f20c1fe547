# Developer tools, not installed.
qt_add_executable(doc_screenshots doc_screenshots.cpp)
target_link_libraries(doc_screenshots PRIVATE markerlabel_widgets Qt6::Test)

qt_add_executable(detection_eval detection_eval.cpp evaltruth.h evaltruth.cpp)
target_link_libraries(detection_eval PRIVATE markerlabel_core Qt6::Concurrent ${OpenCV_LIBS})
target_include_directories(detection_eval SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

qt_add_executable(assist_eval assist_eval.cpp)
target_link_libraries(assist_eval PRIVATE markerlabel_core Qt6::Test)
