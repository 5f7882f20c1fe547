# Desktop integration, manual pages, documentation, and the Debian package (cpack -G DEB).
include(GNUInstallDirs)

set(app_id io.github.markerlabel.MarkerLabel)
install(FILES ${app_id}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${app_id}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/markerlabel.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps RENAME ${app_id}.svg)

# The CLI's manual page is made from its own --help texts, so the two cannot drift apart.
set(cli_man ${CMAKE_CURRENT_BINARY_DIR}/markerlabel-cli.1)
add_custom_command(OUTPUT ${cli_man}.gz ${cli_man}
    COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen $<TARGET_FILE:markerlabel-cli> man --out ${cli_man}
    COMMAND gzip -9nkf ${cli_man}
    DEPENDS markerlabel-cli
    COMMENT "Generating the markerlabel-cli manual page")
set(gui_man ${CMAKE_CURRENT_BINARY_DIR}/markerlabel.1)
add_custom_command(OUTPUT ${gui_man}.gz
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/markerlabel.1 ${gui_man}
    COMMAND gzip -9nf ${gui_man}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/markerlabel.1)
add_custom_target(manpages ALL DEPENDS ${cli_man}.gz ${gui_man}.gz)
install(FILES ${cli_man}.gz ${gui_man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# Debian's place: /usr/share/doc/<package>, with the licence as "copyright".
set(doc_dir ${CMAKE_INSTALL_DATADIR}/doc/markerlabel)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${doc_dir})
# The binaries carry PFFFT, whose licence asks for its notice in the documentation: after ours.
file(READ ${PROJECT_SOURCE_DIR}/LICENSE project_licence)
file(READ ${PROJECT_SOURCE_DIR}/third_party/pffft/COPYING pffft_licence)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/copyright
     "MarkerLabel\n\n${project_licence}\n\nPFFFT (third_party/pffft), in the markerlabel and "
     "markerlabel-cli binaries:\n\n${pffft_licence}")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/copyright DESTINATION ${doc_dir})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${doc_dir}/docs)
# The report's JSON Schema where programs look for data (documentation may be left out of an
# install): /usr/share/markerlabel/report.schema.json.
install(FILES ${PROJECT_SOURCE_DIR}/docs/formats/report.schema.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/markerlabel)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME markerlabel)
set(CPACK_PACKAGE_VENDOR "The MarkerLabel developers")
set(CPACK_PACKAGE_CONTACT "The MarkerLabel developers <developers@markerlabel.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_HOMEPAGE_URL "https://github.com/markerlabel/markerlabel")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_PACKAGE_DESCRIPTION "MarkerLabel labels ArUco markers (RoboCup Logistics League) in frames and
robot videos with OpenCV, lets a person accept or correct each frame with one
key, flags the frames detection missed and exports Ultralytics YOLO datasets.
markerlabel-cli runs every step headless.")
# Libraries the binaries link come from dpkg-shlibdeps; plugins Qt loads at run time do not.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6sql6-sqlite, libqt6svg6")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-qpa-plugins")
include(CPack)
