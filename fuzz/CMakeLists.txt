# libFuzzer targets (clang only). Seeds are in fuzz/corpus/<target>; scripts/fuzz.sh runs them.
set(fuzz_targets fuzz_prediction_line fuzz_yolo_label fuzz_data_yaml fuzz_onnx_output fuzz_onnx_metadata
    fuzz_settings_json fuzz_mcap_records fuzz_ros1_records fuzz_cdr_image fuzz_bag_metadata
    fuzz_image_header)
foreach(target IN LISTS fuzz_targets)
    add_executable(${target} ${target}.cpp fuzzcheck.h fuzz_bag_records.h)
    target_link_libraries(${target} PRIVATE markerlabel_core ${OpenCV_LIBS})
    target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
