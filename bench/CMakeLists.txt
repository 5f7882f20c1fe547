qt_add_executable(bench_annotate bench_annotate.cpp)
target_link_libraries(bench_annotate PRIVATE markerlabel_core ${OpenCV_LIBS})
target_include_directories(bench_annotate SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(bench_annotate PRIVATE MARKERLABEL_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

qt_add_executable(bench_review bench_review.cpp)
target_link_libraries(bench_review PRIVATE markerlabel_widgets Qt6::Test)

qt_add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE markerlabel_core)

qt_add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE markerlabel_core)

qt_add_executable(bench_assist bench_assist.cpp)
target_link_libraries(bench_assist PRIVATE markerlabel_core Qt6::Test)
target_compile_definitions(bench_assist PRIVATE MARKERLABEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

qt_add_executable(bench_bagimport bench_bagimport.cpp)
target_link_libraries(bench_bagimport PRIVATE markerlabel_core PkgConfig::zstd ZLIB::ZLIB ${OpenCV_LIBS})
target_include_directories(bench_bagimport SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Uses the tests' bag writer: built with the tests.
if(TARGET markerlabel_testsupport)
    qt_add_executable(bench_hostile bench_hostile.cpp)
    target_link_libraries(bench_hostile PRIVATE markerlabel_testsupport ${OpenCV_LIBS})
    target_include_directories(bench_hostile SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    add_dependencies(bench_hostile markerlabel-cli)
endif()
