# markerlabel_widgets: thin views over the core models.
qt_add_library(markerlabel_widgets STATIC
    mainwindow.h mainwindow.cpp mainwindowcommands.cpp mainwindowproject.cpp
    canvas/framecanvas.h canvas/framecanvas.cpp
    canvas/labelitem.h canvas/labelitem.cpp
    canvas/labelstyle.h canvas/labelstyle.cpp
    canvas/legendwidget.h canvas/legendwidget.cpp
    dialogs/idpicker.h dialogs/idpicker.cpp
    dialogs/exportdialog.h dialogs/exportdialog.cpp
    dialogs/evaluationdialog.h dialogs/evaluationdialog.cpp
    dialogs/assistdialog.h dialogs/assistdialog.cpp
    dialogs/bagtopicdialog.h dialogs/bagtopicdialog.cpp
    charts/sweepchart.h charts/sweepchart.cpp
    dialogs/settingsdialog.h dialogs/settingsdialog.cpp
    helpoverlay.h helpoverlay.cpp
    labelpanel.h labelpanel.cpp
    startpage.h startpage.cpp
    shortcuts.h shortcuts.cpp
    appsettings.h appsettings.cpp
    theme.h theme.cpp
    translations.h translations.cpp
)
set_target_properties(markerlabel_widgets PROPERTIES AUTOUIC_SEARCH_PATHS ${PROJECT_SOURCE_DIR}/ui)
target_include_directories(markerlabel_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(markerlabel_widgets PUBLIC markerlabel_core Qt6::Widgets Qt6::Charts)
qt_add_resources(markerlabel_widgets "markerlabel_resources"
    PREFIX "/"
    BASE ${PROJECT_SOURCE_DIR}/resources
    FILES ${PROJECT_SOURCE_DIR}/resources/icons/markerlabel.svg)

# Every text of the window goes through tr(); translations/markerlabel_<language>.ts are compiled
# in (target update_translations refreshes them from the sources with lupdate).
find_package(Qt6 6.4 QUIET COMPONENTS LinguistTools)
if(Qt6LinguistTools_FOUND)
    get_target_property(widget_sources markerlabel_widgets SOURCES)
    file(GLOB ts_files ${PROJECT_SOURCE_DIR}/translations/markerlabel_*.ts)
    qt_add_translations(markerlabel_widgets
        TS_FILES ${ts_files}
        RESOURCE_PREFIX /i18n
        SOURCES ${widget_sources} ${PROJECT_SOURCE_DIR}/ui/mainwindow.ui ${PROJECT_SOURCE_DIR}/app/markerlabel/main.cpp
        LUPDATE_OPTIONS -no-obsolete -locations none)
else()
    message(STATUS "Qt6 LinguistTools not found: the window is built without translations")
endif()
