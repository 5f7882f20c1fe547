rosbag2_bagfile_information:
  relative_file_paths: [a_0.mcap]
  compression_mode: file
  compression_format: zstd
