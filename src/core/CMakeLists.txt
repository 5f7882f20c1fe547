# markerlabel_core: everything but widgets. Links Qt Core/Gui/Sql/Concurrent and OpenCV.
qt_add_library(markerlabel_core STATIC
    domain/types.h domain/types.cpp
    domain/records.h domain/records.cpp
    domain/detection.h
    project/projectstore.h project/projectstore.cpp
    project/storesql.h project/storesql.cpp project/storeschema.cpp project/storeframes.cpp
    project/storelabels.cpp project/storepredictions.cpp project/storemerge.cpp
    project/storesources.cpp project/storewalk.cpp
    project/reportwriter.h project/reportwriter.cpp
    media/imageio.h media/imageio.cpp media/imageheader.h media/imageheader.cpp
    media/framewriter.h media/framewriter.cpp
    media/importer.h media/importer.cpp
    media/bagimporter.h media/bagimporter.cpp media/pngencoder.h media/pngencoder.cpp
    bag/bytecursor.h bag/decompress.h bag/decompress.cpp bag/rosimage.h bag/rosimage.cpp
    bag/bagstorage.h bag/mcapreader.cpp bag/ros1reader.cpp bag/sqlitereader.cpp
    bag/rosbag.h bag/rosbag.cpp
    media/naturalsort.h media/naturalsort.cpp
    media/pixelbudget.h media/pixelbudget.cpp
    media/duplicatefinder.h media/duplicatefinder.cpp
    detection/arucoadapter.h detection/arucoadapter.cpp
    domain/markerset.h domain/markerset.cpp
    detection/detectorconfig.h detection/detectorconfig.cpp
    detection/framedetector.h detection/framedetector.cpp
    detection/detectionparams.h detection/detectionparams.cpp
    detection/detectionstages.h detection/stagetimes.h
    detection/detectionrun.h detection/detectionrun.cpp
    detection/plainread.cpp detection/restoration.cpp detection/labelbook.cpp
    detection/softdecoding.cpp detection/hiddenmarkers.cpp detection/reviewflags.cpp
    detection/quadmeasures.h detection/quadmeasures.cpp
    detection/markersnap.h detection/markersnap.cpp
    detection/deblur.h detection/deblur.cpp
    detection/realfft.h detection/realfft.cpp
    detection/blurmeasure.h detection/blurmeasure.cpp
    detection/codescorer.h detection/codescorer.cpp
    detection/cutmarkers.h detection/cutmarkers.cpp
    detection/quadrefine.h detection/quadrefine.cpp
    review/sequencebuilder.h review/sequencebuilder.cpp
    review/framelistmodel.h review/framelistmodel.cpp
    review/flagwords.h review/flagwords.cpp
    review/reviewsession.h review/reviewsession.cpp
    review/neighboursuggester.h review/neighboursuggester.cpp
    media/framecache.h media/framecache.cpp
    jobs/job.h jobs/job.cpp
    jobs/importjob.h jobs/importjob.cpp
    jobs/annotatejob.h jobs/annotatejob.cpp
    jobs/annotatepipeline.h jobs/annotatepipeline.cpp
    jobs/exportjob.h jobs/exportjob.cpp jobs/foxgloveexportjob.h jobs/foxgloveexportjob.cpp
    jobs/sweepjob.h jobs/sweepjob.cpp
    jobs/assistjob.h jobs/assistjob.cpp
    assist/modelproposer.h assist/modelproposer.cpp
    demo/demogenerator.h demo/demogenerator.cpp demo/cameraset.cpp
    demo/demorender.h demo/demorender.cpp
    media/blur.h media/blur.cpp
    media/patchtracker.h media/patchtracker.cpp
    export/yoloformat.h export/yoloformat.cpp
    export/datasetsplitter.h export/datasetsplitter.cpp
    export/augmenter.h export/augmenter.cpp
    export/datasetvalidator.h export/datasetvalidator.cpp
    files/outputfolder.h files/outputfolder.cpp
    files/filelock.h files/filelock.cpp
    files/outputguard.h files/outputguard.cpp
    files/regularfile.h files/regularfile.cpp
    files/contenthash.h files/contenthash.cpp
    export/exportmanifest.h export/exportmanifest.cpp
    export/datasetexporter.h export/datasetexporter.cpp export/datasetwriter.cpp
    export/exportfolder.h export/exportfolder.cpp export/framecheck.h export/framecheck.cpp
    export/mcapwriter.h export/mcapwriter.cpp export/foxgloveexporter.h export/foxgloveexporter.cpp
    export/yoloimporter.h export/yoloimporter.cpp
    evaluation/matching.h evaluation/matching.cpp
    evaluation/predictionreader.h evaluation/predictionreader.cpp
    evaluation/onnxdetector.h evaluation/onnxdetector.cpp
    evaluation/sweep.h evaluation/sweep.cpp
    evaluation/sweepplot.h evaluation/sweepplot.cpp
)
target_include_directories(markerlabel_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(markerlabel_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(markerlabel_core
    PUBLIC Qt6::Core Qt6::Gui Qt6::Sql Qt6::Concurrent Qt6::Svg
    PRIVATE ${OpenCV_LIBS} pffft yaml-cpp PkgConfig::zstd PkgConfig::lz4 PkgConfig::deflate PkgConfig::xxhash BZip2::BZip2 ZLIB::ZLIB)
target_compile_definitions(markerlabel_core PUBLIC
    MARKERLABEL_VERSION="${PROJECT_VERSION}")
