add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(widgets)
