// Image and CompressedImage decoding (CDR and ROS 1 serialization) and the raw conversion on
// any bytes: a decoded message's data lies inside the input; a converted image has the size
// the message declares.
#include "bag/rosimage.h"
#include "fuzzcheck.h"

#include <opencv2/core.hpp>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArrayView bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    for (const RosSerialization serialization : {RosSerialization::Cdr, RosSerialization::Ros1}) {
        for (const RosImageType type : {RosImageType::Raw, RosImageType::Compressed}) {
            QString error;
            const std::optional<RosImageMessage> image =
                decodeRosImage(bytes, type, serialization, &error);
            if (!image) {
                fuzz::require(!error.isEmpty(), "a refused message has an error");
                continue;
            }
            fuzz::require(image->data.isEmpty() || (image->data.data() >= bytes.data() &&
                                                    image->data.data() + image->data.size() <=
                                                        bytes.data() + bytes.size()),
                          "data inside the message");
            compressedImageSuffix(*image);
            if (type != RosImageType::Raw)
                continue;
            const cv::Mat pixels = rawImageToMat(*image, &error, 4000000);
            fuzz::require(pixels.empty() ? !error.isEmpty()
                                         : pixels.cols == int(image->width) &&
                                               pixels.rows == int(image->height),
                          "the declared size, or an error");
        }
    }
    return 0;
}
