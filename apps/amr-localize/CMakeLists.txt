find_package(OpenCV REQUIRED COMPONENTS core imgproc)
amr_add_app(amr-localize SOURCES main.cpp DEPS amr::localization amr::io amr::maps amr::core opencv_core opencv_imgproc)
