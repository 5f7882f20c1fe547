#pragma once

#include <QByteArrayView>
#include <QString>

#include <optional>

namespace cv {
class Mat;
}

namespace markerlabel {

// The two camera message types a bag carries, in either ROS version's serialization.
enum class RosImageType { Raw, Compressed }; // sensor_msgs/Image, sensor_msgs/CompressedImage
enum class RosSerialization { Cdr, Ros1 };   // ROS 2 (CDR, XCDR1) or ROS 1 (packed, no alignment)

// The image type of a topic's type name (ROS 1 `sensor_msgs/Image`, ROS 2
// `sensor_msgs/msg/Image`), or nothing for any other type.
std::optional<RosImageType> rosImageTypeOf(const QString &typeName);

// One decoded image message. `data` points into the serialized message.
struct RosImageMessage {
    qint64 stampNs = 0;
    QString frameId;
    // sensor_msgs/Image
    quint32 height = 0;
    quint32 width = 0;
    QString encoding;
    bool bigEndian = false;
    quint32 step = 0;
    // sensor_msgs/CompressedImage
    QString format;
    QByteArrayView data;
};

// Decodes a serialized Image or CompressedImage; nothing (and `error`) for bytes that do not hold
// one (too short, lengths past the end, an unknown CDR encapsulation).
std::optional<RosImageMessage> decodeRosImage(QByteArrayView message, RosImageType type,
                                              RosSerialization serialization, QString *error);

// The raw image as an 8- or 16-bit OpenCV image, without loss: colour as BGR (alpha dropped,
// Bayer demosaiced as cv_bridge does, YUV 4:2:2 converted), grey as one channel, 16-bit kept
// 16-bit in machine order. Empty (and `error`) for an encoding not supported or data shorter
// than height × step, or over `maxPixels` (checked before anything is allocated).
cv::Mat rawImageToMat(const RosImageMessage &image, QString *error, qint64 maxPixels);
// The raw encodings rawImageToMat reads.
QString supportedRawEncodings();

// What a CompressedImage's data is, by its magic bytes ("jpg", "png", "tiff"), whatever its
// `format` string says (image_transport writes e.g. "rgb8; jpeg compressed bgr8"); empty for
// anything else.
QString compressedImageSuffix(const RosImageMessage &image);

// Checks a message definition carried by the bag (`.msg` text: ROS 2 `ros2msg` or ROS 1
// `message_definition`) against the field layout decodeRosImage reads. Empty when it matches
// (or there is no definition to check), else what differs.
QString checkImageDefinition(const QString &definition, RosImageType type,
                             RosSerialization serialization);

} // namespace markerlabel
