# The CLI's commands as a library, so app/cli compiles only main() and tests can call it.
qt_add_library(markerlabel_cli STATIC
    cliapp.h cliapp.cpp
    clicommon.h clicommon.cpp
    commandline.h commandline.cpp
    commands/annotate.cpp commands/merge.cpp commands/report.cpp commands/export.cpp
    commands/importyolo.cpp commands/sweep.cpp commands/demo.cpp
    commands/assist.cpp commands/baginfo.cpp
    manpage.h manpage.cpp
    progressprinter.h progressprinter.cpp
)
target_include_directories(markerlabel_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(markerlabel_cli PUBLIC markerlabel_core)
