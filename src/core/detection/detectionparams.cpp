#include "detection/detectionparams.h"

#include "files/regularfile.h"

#include <QHash>
#include <QJsonArray>
#include <QJsonDocument>

#include <algorithm>

#include <cmath>
#include <limits>
#include <type_traits>

namespace markerlabel {

namespace {
// One field: where it lives in JSON, its unit, its range and why it has its value. The data each
// value was chosen on, and what was measured against it, are in docs/decisions.md.
template<typename T> struct Field {
    const char *group;
    const char *name;
    T &value;
    const char *unit;
    double lowest;
    double highest;
    const char *reason;
};

constexpr double kAny = std::numeric_limits<double>::max();

// Hands every field of a `Params` (const or not) to `visit` as a Field.
template<typename Params, typename Visit> struct FieldVisitor {
    using D = std::conditional_t<std::is_const_v<Params>, const double, double>;
    using I = std::conditional_t<std::is_const_v<Params>, const int, int>;
    Visit &visit;
    void d(const char *g, const char *n, D &v, const char *unit, double lo, double hi,
           const char *why)
    {
        visit(Field<D>{g, n, v, unit, lo, hi, why});
    }
    void i(const char *g, const char *n, I &v, const char *unit, double lo, double hi,
           const char *why)
    {
        visit(Field<I>{g, n, v, unit, lo, hi, why});
    }
};

// The fields of the gate, the plain read and the restorations.
template<typename Params, typename F> void passFields(Params &p, F &f)
{
    f.i("gate", "smallest_readable", p.gate.smallestReadable, "px", 4, 1000,
        "the smallest square any search looks at (half of it at half size); a frame under four "
        "times it has no robust passes");
    f.d("gate", "low_sharpness", p.gate.lowSharpness, "Laplacian variance", 0, kAny,
        "below it the robust passes run even on a frame whose reads look complete");
    f.d("gate", "blurred_frame", p.gate.blurredFrame, "0..1", 0, 1,
        "directional blur above which a frame with no read counts as blurred");
    f.d("gate", "marker_like_border", p.gate.markerLikeBorder, "share of cells", 0, 1,
        "a rejected square whose border is this dark may be an unread marker: the passes run");
    f.d("gate", "marker_like_inner_min", p.gate.markerLikeInnerMin, "share of cells", 0, 1,
        "a marker's inner cells mix dark and light: at least this share dark");
    f.d("gate", "marker_like_inner_max", p.gate.markerLikeInnerMax, "share of cells", 0, 1,
        "and at most this share");
    f.i("plain", "min_marker_side", p.plain.minMarkerSide, "px", 1, 10000,
        "OpenCV reads spurious IDs off small blobs: below it a read needs a clear fit of its code");
    f.d("plain", "blurred_edge", p.plain.blurredEdge, "edge width / side", 0, 1,
        "sharp markers measure up to 0.043 (0.30 of a cell), blurred readable ones mostly more");
    f.d("plain", "small_fit", p.plain.smallFit, "correlation", -1, 1,
        "a small read is kept where its own code fits its cells this well");
    f.d("plain", "small_margin", p.plain.smallMargin, "correlation", 0, 2,
        "and leads every other code by this much (a perfect read leads by about 0.2)");
    f.d("plain", "same_place_iou", p.plain.samePlaceIou, "box IoU", 0.3, 0.9,
        "two reads or squares overlapping this much are one place (one marker)");
    f.d("restoration", "noise_to_signal", p.restoration.noiseToSignal, "Wiener ratio", 1e-6, 1,
        "0.003 rings on the cameras' noise, 0.03 leaves too much blur");
    f.d("restoration", "shortest_streak", p.restoration.shortestStreak, "px at half size", 1, 100,
        "shorter streaks do not defeat thresholding");
    f.d("restoration", "longest_streak", p.restoration.longestStreak, "px at half size", 1, 100,
        "the longest streak the cepstrum is searched for (60 px on the frame)");
    f.d("restoration", "streak_overshoot", p.restoration.streakOvershoot, "px at half size", 0,
        kAny, "the cepstrum's peak sits about a pixel beyond the streak");
    f.d("restoration", "quarter_overshoot", p.restoration.quarterOvershoot, "px at quarter size", 0,
        kAny, "the same at quarter size, where the half image's overshoot is halved and rounded");
    f.d("restoration", "defocus_isotropy", p.restoration.defocusIsotropy, "0..1", 0, 1,
        "a cepstrum dip this round is defocus: a disc's deconvolution as well");
    f.d("restoration", "defocus_radius_per_length", p.restoration.defocusRadiusPerLength,
        "disc radius / dip radius", 0, 4, "the cepstrum's ring sits at about the disc's diameter");
}

// The fields of soft decoding.
template<typename Params, typename F> void softFields(Params &p, F &f)
{
    f.d("soft", "fit", p.soft.fit, "correlation", -1, 1,
        "a soft read: the best code fits the cell means this well");
    f.d("soft", "margin", p.soft.margin, "correlation", 0, 2,
        "and leads the best other ID of the whole dictionary by this much");
    f.d("soft", "border", p.soft.border, "0..1", 0, 1,
        "inside a border this much darker than the light margin");
    f.d("soft", "hint_fit", p.soft.hintFit, "correlation", -1, 1,
        "a weaker fit of a whitelisted code flags the frame (no label)");
    f.d("soft", "hint_margin", p.soft.hintMargin, "correlation", 0, 2, "its lead for that");
    f.d("soft", "blurred_hint_fit", p.soft.blurredHintFit, "correlation", -1, 1,
        "on a blurred frame a whitelisted code fitting this well flags the frame");
    f.d("soft", "blurred_hint_lead", p.soft.blurredHintLead, "correlation", 0, 2,
        "when within this of the dictionary's best code (blurred cells fit several codes alike)");
    f.d("soft", "blurred_hint_border", p.soft.blurredHintBorder, "0..1", 0, 1,
        "inside a border at least this dark");
    f.i("soft", "squares_per_place", p.soft.squaresPerPlace, "squares", 1, 100,
        "the windows and images fit a blurred outline differently: this many tries per place");
    f.d("soft", "restored_rough_contrast", p.soft.restoredRoughContrast, "grey levels", 0, 255,
        "a dark region of a restored image is fitted from this outline contrast up");
    f.d("soft", "clipped_edge_contrast", p.soft.clippedEdgeContrast, "grey levels", 0, 255,
        "a completed square with a covered corner is fitted from this contrast up");
    f.i("soft", "whitelist_share", p.soft.whitelistShare, "dictionary size / whitelist", 1, 1000,
        "soft reads only where the whitelist is this small a part of the dictionary: textures fit "
        "some code of a whole dictionary");
}

// The fields of the searches for hidden markers and of the flags.
template<typename Params, typename F> void hiddenFields(Params &p, F &f)
{
    f.i("cut", "visible_bits", p.cut.visibleBits, "inner cells", 1, 49,
        "a cut square shows at least this many inner cells");
    f.d("cut", "fit", p.cut.fit, "correlation", -1, 1, "and its best code fits them this well");
    f.d("cut", "border", p.cut.border, "0..1", 0, 1,
        "inside a border this dark, with a whitelisted code among the best");
    f.d("cut", "clear_border", p.cut.clearBorder, "0..1", 0, 1,
        "or a border this dark, whatever code fits best");
    f.d("cut", "whitelisted_lead", p.cut.whitelistedLead, "correlation", 0, 2,
        "among the best: within this of the best code");
    f.d("cut", "edge_contrast", p.cut.edgeContrast, "grey levels", 0, 255,
        "the square's outline against its margin: texture squares mostly under 40");
    f.d("cut", "rough_contrast", p.cut.roughContrast, "grey levels", 0, 255,
        "a rough square on a restored image is fitted from this contrast up");
    f.d("cut", "rough_full_contrast", p.cut.roughFullContrast, "grey levels", 0, 255,
        "the same on the frame, where squares are completed in more ways");
    f.d("cut", "ring_separation", p.cut.ringSeparation, "ring separation", -kAny, 1,
        "cut markers separate 0.53 and up, texture squares mostly under 0.3");
    f.d("cut", "restored_ring_separation", p.cut.restoredRingSeparation, "ring separation", -kAny,
        1, "restoration rings the border cells next to the margin: they separate less");
    f.d("cut", "inner_spread", p.cut.innerSpread, "inner spread", 0, kAny,
        "light and dark cells among the visible ones: a flat dark region fits some code by chance");
    f.d("cut", "size_step", p.cut.sizeStep, "share of size", 0, 0.5,
        "the fitted square is also tried this much smaller and larger");
    f.d("cut", "blurred_edge_contrast", p.cut.blurredEdgeContrast, "grey levels", 0, 255,
        "on a blurred frame a strong outline around light and dark cells is enough");
    f.d("cut", "blurred_border", p.cut.blurredBorder, "0..1", 0, 1, "with a border this dark");
    f.d("cut", "blurred_inner_spread", p.cut.blurredInnerSpread, "inner spread", 0, kAny,
        "and inner cells this far apart");
    f.d("cut", "clear_frame_border", p.cut.clearFrameBorder, "0..1", 0, 1,
        "on any frame, a clearly printed frame: a border this dark");
    f.d("cut", "clear_frame_ring_separation", p.cut.clearFrameRingSeparation, "ring separation",
        -kAny, 1, "rings this cleanly apart");
    f.d("cut", "clear_frame_edge_contrast", p.cut.clearFrameEdgeContrast, "grey levels", 0, 255,
        "and an outline this sharp, whatever code the cells fit");
    f.d("covered", "cover_along_sides", p.covered.coverAlongSides, "share of side", 0, 1,
        "a cover reaches up to this far along the sides from its corner");
    f.d("covered", "cover_to_centre", p.covered.coverToCentre, "share", 0, 1,
        "and this far towards the centre");
    f.d("covered", "cover_past_corner", p.covered.coverPastCorner, "share", 0, 2,
        "and this far past the corner, over the margin");
    f.d("covered", "clearly_dark_by", p.covered.clearlyDarkBy, "grey levels", 0, 255,
        "clearly dark pixels part a marker from a grey cover that runs into the scene");
    f.d("covered", "clearly_dark_rough_contrast", p.covered.clearlyDarkRoughContrast, "grey levels",
        0, 255, "such a square is fitted on the frame from this contrast up");
    f.d("covered", "clearly_dark_restored_rough_contrast",
        p.covered.clearlyDarkRestoredRoughContrast, "grey levels", 0, 255,
        "and on the restored half image from this one up");
    f.i("flags", "border_margin", p.flags.borderMargin, "px", 0, 10000,
        "a label this close to the edge may be of a cut marker: marker_at_border");
}

// Calls `visit(Field)` for every field of `p`, in the order of the docs' table.
template<typename Params, typename Visit> void forEachField(Params &p, Visit &&visit)
{
    FieldVisitor<Params, std::remove_reference_t<Visit>> f{visit};
    passFields(p, f);
    softFields(p, f);
    hiddenFields(p, f);
}

// Reads one field where `group` has it; a count must be a whole number.
template<typename T> bool readField(const QJsonObject &group, Field<T> f, QString *error)
{
    const QJsonValue v = group.value(QLatin1String(f.name));
    if (v.isUndefined())
        return true;
    constexpr bool whole = std::is_same_v<T, int>;
    const double n = v.toDouble(std::nan(""));
    if (!v.isDouble() || (whole && n != std::floor(n)) || !(n >= f.lowest && n <= f.highest)) {
        const QByteArray given = QJsonDocument(QJsonArray{v}).toJson(QJsonDocument::Compact);
        *error = QStringLiteral("%1.%2 takes %3 from %4 to %5, not %6")
                     .arg(QLatin1String(f.group), QLatin1String(f.name),
                          whole ? QStringLiteral("a whole number") : QStringLiteral("a number"))
                     .arg(f.lowest)
                     .arg(f.highest)
                     .arg(QString::fromUtf8(given.mid(1).chopped(1)));
        return false;
    }
    f.value = T(n);
    return true;
}
} // namespace

const QList<RuleFamily> &ruleFamilies()
{
    static const QList<RuleFamily> families{
        {rule::HalfRead, "OpenCV on the half image too, its reads confirmed on the frame"},
        {rule::Restoration, "the deblurred passes: the streak undone at half and quarter size"},
        {rule::QuarterRestoration, "the restored quarter image (its pass and soft decoding)"},
        {rule::Refocus, "a disc's deconvolution where the frame looks defocused"},
        {rule::FrameRestoredCheck, "a restored read checked on the frame restored around it"},
        {rule::SoftLabels, "soft decoding of unread squares makes labels and suggestions"},
        {rule::SoftHints, "a weaker fit of a whitelisted code flags rejected_candidates"},
        {rule::BlurredHints, "on a blurred frame, a whitelisted code among the best flags"},
        {rule::ClippedSquares, "squares with a covered corner completed for soft decoding"},
        {rule::RestoredSquares, "dark regions of the restored images fitted as squares"},
        {rule::CutMarkers, "squares cut by the border flag marker_cut"},
        {rule::CutDepths, "a cut square's hidden side tried at a few depths"},
        {rule::CutBlurred, "on a blurred frame, a strong cut outline around cells flags"},
        {rule::CutClearFrame, "a clearly printed cut frame flags whatever code it fits"},
        {rule::CoveredMarkers, "squares with a corner covered flag marker_covered"},
        {rule::CoveredClearlyDark, "covered markers found on the clearly dark pixels"},
        {rule::SmallMarkerHints, "a small read too unclear to label flags small_marker"},
        {rule::UnreadableBlur, "a blurred frame with no label flags unreadable_blur"},
    };
    return families;
}

QJsonObject DetectionParams::toJson() const
{
    QJsonObject groups;
    forEachField(*this, [&](auto f) {
        QJsonObject group = groups.value(QLatin1String(f.group)).toObject();
        group.insert(QLatin1String(f.name), f.value);
        groups.insert(QLatin1String(f.group), group);
    });
    groups.insert(QStringLiteral("off"), QJsonArray::fromStringList(off));
    return groups;
}

std::optional<DetectionParams> DetectionParams::fromJson(const QJsonObject &json, QString *error)
{
    QString problem;
    DetectionParams p;
    QStringList knownGroups{QStringLiteral("off")};
    QHash<QString, QStringList> knownFields;
    forEachField(p, [&](auto f) {
        if (!knownGroups.contains(QLatin1String(f.group)))
            knownGroups << QLatin1String(f.group);
        knownFields[QLatin1String(f.group)] << QLatin1String(f.name);
    });
    for (auto it = json.begin(); it != json.end() && problem.isEmpty(); ++it) {
        if (!knownGroups.contains(it.key()))
            problem = QStringLiteral("unknown group '%1' (known: %2)")
                          .arg(it.key(), knownGroups.join(QStringLiteral(", ")));
        else if (it.key() != QLatin1String("off") && !it.value().isObject())
            problem = QStringLiteral("%1 must be an object of fields").arg(it.key());
        else if (it.value().isObject())
            for (const QString &name : it.value().toObject().keys())
                if (!knownFields.value(it.key()).contains(name)) {
                    problem = QStringLiteral("unknown field %1.%2").arg(it.key(), name);
                    break;
                }
    }
    if (problem.isEmpty())
        forEachField(p, [&](auto f) {
            if (problem.isEmpty())
                readField(json.value(QLatin1String(f.group)).toObject(), f, &problem);
        });
    if (problem.isEmpty() && p.restoration.shortestStreak > p.restoration.longestStreak)
        problem = QStringLiteral("restoration.shortest_streak must not exceed longest_streak");
    if (problem.isEmpty() && json.contains(QLatin1String("off"))) {
        if (!json.value(QLatin1String("off")).isArray())
            problem = QStringLiteral("off must be a list of rule families");
        for (const QJsonValue &v : json.value(QLatin1String("off")).toArray()) {
            const bool known = std::any_of(
                ruleFamilies().cbegin(), ruleFamilies().cend(),
                [&](const RuleFamily &r) { return v.toString() == QLatin1String(r.name); });
            if (!known && problem.isEmpty()) {
                QStringList names;
                for (const RuleFamily &r : ruleFamilies())
                    names << QLatin1String(r.name);
                problem = QStringLiteral("off: unknown rule family '%1' (known: %2)")
                              .arg(v.toString(), names.join(QStringLiteral(", ")));
            }
            if (!p.off.contains(v.toString()))
                p.off << v.toString();
        }
    }
    if (!problem.isEmpty()) {
        if (error)
            *error = problem;
        return std::nullopt;
    }
    return p;
}

std::optional<DetectionParams> DetectionParams::fromFile(const QString &path, QString *error)
{
    QString problem;
    const std::optional<QByteArray> bytes = readRegularFile(path, 1 << 20, &problem);
    if (!bytes) {
        *error = QStringLiteral("%1: %2").arg(path, problem);
        return std::nullopt;
    }
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(*bytes, &parseError);
    if (!doc.isObject()) {
        const qsizetype line = bytes->left(parseError.offset).count('\n') + 1;
        *error = doc.isNull()
                     ? QStringLiteral("%1:%2: %3").arg(path).arg(line).arg(parseError.errorString())
                     : QStringLiteral("%1: not a JSON object of parameter groups").arg(path);
        return std::nullopt;
    }
    std::optional<DetectionParams> params = fromJson(doc.object(), &problem);
    if (!params)
        *error = QStringLiteral("%1: %2").arg(path, problem);
    return params;
}

QStringList DetectionParams::fieldTable()
{
    QStringList lines;
    const DetectionParams defaults;
    forEachField(defaults, [&](auto f) {
        const auto bound = [](double v) {
            return std::abs(v) == kAny ? QStringLiteral("any") : QString::number(v);
        };
        lines << QStringLiteral("| %1.%2 | %3 | %4 | %5 to %6 | %7 |")
                     .arg(QLatin1String(f.group), QLatin1String(f.name))
                     .arg(f.value)
                     .arg(QLatin1String(f.unit), bound(f.lowest), bound(f.highest),
                          QLatin1String(f.reason));
    });
    return lines;
}

} // namespace markerlabel
