# Developer tools, not installed.
qt_add_executable(doc_screenshots doc_screenshots.cpp)
target_link_libraries(doc_screenshots PRIVATE markerlabel_widgets Qt6::Test)
