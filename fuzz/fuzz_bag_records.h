#pragma once

// Shared by the MCAP and ROS 1 record fuzzers: read every record of `data` with `reader`, decode
// every image message on the way, and check what the reader promises: a failed read names its
// problem, every message names a declared connection, and decoded pixels come from the bytes.

#include "bag/bagstorage.h"
#include "fuzzcheck.h"

#include <opencv2/core.hpp>

namespace markerlabel::fuzz {

inline void readAllRecords(BagStorageReader &reader)
{
    const bool ok = reader.read([&](const BagRecord &record) {
        require(record.connection >= 0 && record.connection < reader.connections().size(),
                "a message of a declared connection");
        const BagConnection &c = reader.connections().at(record.connection);
        const std::optional<RosImageType> type = rosImageTypeOf(c.type);
        if (!type)
            return true;
        QString error;
        checkImageDefinition(c.definition, *type, c.serialization);
        const std::optional<RosImageMessage> image =
            decodeRosImage(record.data, *type, c.serialization, &error);
        require(image || !error.isEmpty(), "an undecodable message has an error");
        if (image && *type == RosImageType::Raw) {
            const cv::Mat pixels = rawImageToMat(*image, &error, 4000000);
            require(!pixels.empty() || !error.isEmpty(), "an unconvertible image has an error");
        }
        return true;
    });
    require(ok || !reader.error().isEmpty(), "a failed read says why");
}

} // namespace markerlabel::fuzz
