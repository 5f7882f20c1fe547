qt_add_executable(markerlabel markerlabel/main.cpp)
target_link_libraries(markerlabel PRIVATE markerlabel_widgets)

qt_add_executable(markerlabel-cli cli/main.cpp)
set_target_properties(markerlabel-cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_target_properties(markerlabel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/markerlabel)
target_link_libraries(markerlabel-cli PRIVATE markerlabel_cli)

install(TARGETS markerlabel markerlabel-cli RUNTIME DESTINATION bin)
