#pragma once

// Soft decoding of a marker candidate against every code of its dictionary. Internal to src/core.
//
// OpenCV decodes a candidate by thresholding each cell into a bit and correcting a few wrong
// bits; a blurred cell sits near the threshold and a small square's cells are a few pixels, so
// either reads are lost or, rarely, an ID is invented. Here each cell keeps its mean intensity
// and the whole pattern is compared with every code (in all four rotations): a read is believable
// when its code fits clearly better than any other code of the dictionary — so a foreign marker,
// printed in the same dictionary but outside the whitelist, is matched to its own code and never
// to a whitelisted one.

#include "detection/arucoadapter.h"

#include <cstdint>
#include <limits>
#include <vector>

namespace markerlabel::aruco {

struct CodeScore {
    int id = -1;           // best code of the dictionary; -1 if the candidate has no contrast
    double fit = 0;        // correlation of the cell means with the best code, up to 1
    double margin = 0;     // fit of the best code minus that of the best other ID
    double borderDark = 0; // darkness of the marker's border cells against its light margin, 0..1
    int visibleBits = 0;   // inner cells inside the image
    // How cleanly the visible border cells are all darker than every visible margin cell: the
    // lightest border cell's gap to the darkest margin cell, as a share of their means' gap
    // (1: two flat levels; below 0: some border cell is lighter than some margin cell).
    double ringSeparation = 0;
    // The visible inner cells' range, lightest minus darkest, as a share of the margin's light
    // over the border's dark (about 1 where light and dark cells are seen; near 0 on a flat
    // dark region, which correlates with some code by chance when few cells are visible).
    double innerSpread = 0;
    Quad corners; // the candidate's corners in OpenCV's order for the best code
};

struct RectifiedCells; // a candidate's cell means and which of them are seen (codescorer.cpp)

class CodeScorer
{
public:
    explicit CodeScorer(int dictionaryId);

    // `quad` in `gray`'s pixel coordinates, any corner first. Part of it may lie outside the
    // image (a marker cut by the border): only the cells inside are compared, and with fewer
    // cells more codes fit alike, so the margin shrinks as it should.
    // `fitPerId`, if given, receives every ID's best fit (over the rotations). Below `minBorder`
    // (borderDark) or `minRingSeparation` (ringSeparation) the codes are not compared at all (id
    // stays -1): nothing marker-like to read.
    CodeScore score(const cv::Mat &gray, const Quad &quad, std::vector<double> *fitPerId = nullptr,
                    double minBorder = 0,
                    double minRingSeparation = -std::numeric_limits<double>::infinity()) const;
    // The same once per area of `hiddenAreas` (where something in front may cover the marker,
    // tried in turn; an empty area hides nothing): the cells whose centres lie in it count as
    // not visible, like cells outside the image. The square is rectified once for all.
    std::vector<CodeScore>
    scoreEachHidden(const cv::Mat &gray, const Quad &quad,
                    const std::vector<std::vector<cv::Point2f>> &hiddenAreas, double minBorder = 0,
                    double minRingSeparation = -std::numeric_limits<double>::infinity()) const;
    int bitsPerMarker() const { return m_bits * m_bits; }

private:
    CodeScore scoreCells(const RectifiedCells &cells, const Quad &quad,
                         std::vector<double> *fitPerId, double minBorder,
                         double minRingSeparation) const;
    bool compareCodes(const std::vector<float> &cellsOfView, int shift,
                      std::vector<double> *bestPerId, double *best, int *bestId,
                      int *bestShift) const;

    int m_bits = 0; // inner bits per side (5 for DICT_ARUCO_ORIGINAL); 0: no codes to compare
    // Per ID: its light bits (row by row), the same in groups of kGroupBits cells (a mask per
    // group), and the norm of its bits as +-1, centred (0 for a uniform code).
    static constexpr int kGroupBits = 5;
    static constexpr int kMaxGroups = 10; // up to 7x7 bits, OpenCV's largest dictionaries
    int m_groups = 0;
    std::vector<std::uint64_t> m_lightBitsPerId;
    std::vector<unsigned char> m_lightMasksPerId; // m_groups per ID
    std::vector<double> m_fullNormPerId;
};

} // namespace markerlabel::aruco
