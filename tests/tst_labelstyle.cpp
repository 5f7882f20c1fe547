#include "canvas/labelstyle.h"
#include "canvas/legendwidget.h"
#include "review/framelistmodel.h"

#include <QTest>

#include <array>
#include <cmath>

using namespace markerlabel;

namespace {
using Lab = std::array<double, 3>;

double linear(double c)
{
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Colour-vision deficiency as Viénot, Brettel and Mollon (1999) simulate it, in linear RGB.
enum class Vision { Normal, Protanopia, Deuteranopia };
std::array<double, 3> seenAs(const QColor &c, Vision vision)
{
    const std::array<double, 3> rgb{linear(c.red()), linear(c.green()), linear(c.blue())};
    static const double normal[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const double protan[3][3] = {
        {0.11238, 0.88762, 0}, {0.11238, 0.88762, 0}, {0.00401, -0.00401, 1}};
    static const double deutan[3][3] = {
        {0.29275, 0.70725, 0}, {0.29275, 0.70725, 0}, {-0.02234, 0.02234, 1}};
    const double(*m)[3] = vision == Vision::Normal       ? normal
                          : vision == Vision::Protanopia ? protan
                                                         : deutan;
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i)
        out[i] = std::clamp(m[i][0] * rgb[0] + m[i][1] * rgb[1] + m[i][2] * rgb[2], 0.0, 1.0);
    return out;
}

Lab toLab(const std::array<double, 3> &rgb)
{
    const double x = (0.4124 * rgb[0] + 0.3576 * rgb[1] + 0.1805 * rgb[2]) / 0.95047;
    const double y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    const double z = (0.0193 * rgb[0] + 0.1192 * rgb[1] + 0.9505 * rgb[2]) / 1.08883;
    auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
    return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

double degrees(double radians)
{
    return radians * 180.0 / M_PI;
}
double radians(double degrees)
{
    return degrees * M_PI / 180.0;
}

// CIEDE2000 colour difference (Sharma, Wu, Dalal 2005): about 2 is just noticeable, 20 is plain.
double deltaE2000(const Lab &a, const Lab &b)
{
    const double c1 = std::hypot(a[1], a[2]), c2 = std::hypot(b[1], b[2]), cMean = (c1 + c2) / 2;
    const double g =
        0.5 * (1 - std::sqrt(std::pow(cMean, 7) / (std::pow(cMean, 7) + std::pow(25.0, 7))));
    const double a1 = (1 + g) * a[1], a2 = (1 + g) * b[1];
    const double c1p = std::hypot(a1, a[2]), c2p = std::hypot(a2, b[2]);
    auto hue = [](double y, double x) {
        return x == 0 && y == 0 ? 0.0 : std::fmod(degrees(std::atan2(y, x)) + 360, 360);
    };
    const double h1 = hue(a[2], a1), h2 = hue(b[2], a2);
    const double dL = b[0] - a[0], dC = c2p - c1p;
    double dh = 0;
    if (c1p * c2p != 0)
        dh = std::abs(h2 - h1) <= 180 ? h2 - h1 : (h2 - h1 > 180 ? h2 - h1 - 360 : h2 - h1 + 360);
    const double dH = 2 * std::sqrt(c1p * c2p) * std::sin(radians(dh / 2));
    const double lMean = (a[0] + b[0]) / 2, cpMean = (c1p + c2p) / 2;
    double hMean = h1 + h2;
    if (c1p * c2p != 0)
        hMean = std::abs(h1 - h2) <= 180
                    ? (h1 + h2) / 2
                    : (h1 + h2 < 360 ? (h1 + h2 + 360) / 2 : (h1 + h2 - 360) / 2);
    const double t = 1 - 0.17 * std::cos(radians(hMean - 30)) +
                     0.24 * std::cos(radians(2 * hMean)) + 0.32 * std::cos(radians(3 * hMean + 6)) -
                     0.20 * std::cos(radians(4 * hMean - 63));
    const double dTheta = 30 * std::exp(-std::pow((hMean - 275) / 25, 2));
    const double rc =
        2 * std::sqrt(std::pow(cpMean, 7) / (std::pow(cpMean, 7) + std::pow(25.0, 7)));
    const double sl = 1 + 0.015 * std::pow(lMean - 50, 2) / std::sqrt(20 + std::pow(lMean - 50, 2));
    const double sc = 1 + 0.045 * cpMean, sh = 1 + 0.015 * cpMean * t;
    const double rt = -std::sin(radians(2 * dTheta)) * rc;
    return std::sqrt(std::pow(dL / sl, 2) + std::pow(dC / sc, 2) + std::pow(dH / sh, 2) +
                     rt * (dC / sc) * (dH / sh));
}

double difference(const QColor &a, const QColor &b, Vision vision)
{
    return deltaE2000(toLab(seenAs(a, vision)), toLab(seenAs(b, vision)));
}

const LabelStyle::Kind labelKinds[] = {LabelStyle::Kind::Automatic, LabelStyle::Kind::Suggested,
                                       LabelStyle::Kind::Accepted, LabelStyle::Kind::Manual,
                                       LabelStyle::Kind::Rejected};
} // namespace

class TestLabelStyle : public QObject
{
    Q_OBJECT
private slots:
    // Published reference pairs (Sharma et al. 2005, table 1): the measure itself is right.
    void deltaEMatchesTheReference()
    {
        QVERIFY(std::abs(deltaE2000({50, 2.6772, -79.7751}, {50, 0, -82.7485}) - 2.0425) < 1e-3);
        QVERIFY(std::abs(deltaE2000({50, 2.5, 0}, {73, 25, -18}) - 27.1492) < 1e-3);
        QVERIFY(std::abs(deltaE2000({60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}) -
                         1.2644) < 1e-3);
    }

    // Automatic and accepted (and every other pair of label states) differ plainly for readers with
    // normal vision, protanopia and deuteranopia — green #2ECC71 against teal #1ABC9C did not.
    void statusColoursStayApart_data()
    {
        QTest::addColumn<int>("vision");
        QTest::newRow("normal") << int(Vision::Normal);
        QTest::newRow("protanopia") << int(Vision::Protanopia);
        QTest::newRow("deuteranopia") << int(Vision::Deuteranopia);
    }
    void statusColoursStayApart()
    {
        QFETCH(int, vision);
        for (LabelStyle::Kind a : labelKinds)
            for (LabelStyle::Kind b : labelKinds) {
                if (a >= b)
                    continue;
                const double d = difference(LabelStyle::look(a).colour, LabelStyle::look(b).colour,
                                            Vision(vision));
                QVERIFY2(d >= 20,
                         qPrintable(QStringLiteral("%1 vs %2: ΔE2000 %3")
                                        .arg(LabelStyle::look(a).name, LabelStyle::look(b).name)
                                        .arg(d)));
            }
        // The old pair, as a check that the measure sees the problem.
        QVERIFY(difference(QColor(0x2e, 0xcc, 0x71), QColor(0x1a, 0xbc, 0x9c), Vision::Normal) <
                20);
    }

    // The line says it again without colour: solid for what a person confirmed or drew, broken
    // for everything still open.
    void lineStylesCarryTheStatus()
    {
        QCOMPARE(LabelStyle::look(LabelStyle::Kind::Accepted).line, Qt::SolidLine);
        QCOMPARE(LabelStyle::look(LabelStyle::Kind::Manual).line, Qt::SolidLine);
        QSet<int> open;
        for (LabelStyle::Kind k : {LabelStyle::Kind::Automatic, LabelStyle::Kind::Suggested,
                                   LabelStyle::Kind::Rejected}) {
            QVERIFY(LabelStyle::look(k).line != Qt::SolidLine);
            open.insert(int(LabelStyle::look(k).line));
        }
        QCOMPARE(open.size(), 3); // and each open state its own pattern
        // An ignored marker is grey: it must not look like any label.
        QVERIFY(LabelStyle::look(LabelStyle::Kind::Ignored).colour.hsvSaturation() < 20);
        // Nor may the outline of a place a flag points at (white, with a pattern of its own).
        const LabelStyle::Look hint = LabelStyle::look(LabelStyle::Kind::Hint);
        QVERIFY(hint.colour.hsvSaturation() < 20);
        for (LabelStyle::Kind k : labelKinds)
            QVERIFY(LabelStyle::look(k).line != hint.line);
        QVERIFY(LabelStyle::look(LabelStyle::Kind::Ignored).line != hint.line);
    }

    void kindFollowsStatusAndSource_data()
    {
        QTest::addColumn<int>("status");
        QTest::addColumn<int>("source");
        QTest::addColumn<int>("kind");
        QTest::newRow("auto") << int(LabelStatus::Auto) << int(LabelSource::Aruco)
                              << int(LabelStyle::Kind::Automatic);
        QTest::newRow("suggested") << int(LabelStatus::Suggested) << int(LabelSource::Propagated)
                                   << int(LabelStyle::Kind::Suggested);
        QTest::newRow("accepted") << int(LabelStatus::Accepted) << int(LabelSource::Aruco)
                                  << int(LabelStyle::Kind::Accepted);
        QTest::newRow("manual") << int(LabelStatus::Accepted) << int(LabelSource::Manual)
                                << int(LabelStyle::Kind::Manual);
        QTest::newRow("rejected manual") << int(LabelStatus::Rejected) << int(LabelSource::Manual)
                                         << int(LabelStyle::Kind::Rejected);
    }
    void kindFollowsStatusAndSource()
    {
        QFETCH(int, status);
        QFETCH(int, source);
        QFETCH(int, kind);
        Label l;
        l.status = LabelStatus(status);
        l.source = LabelSource(source);
        QCOMPARE(int(LabelStyle::kindOf(l)), kind);
    }

    // The legend shows every look the canvas draws and every square the list shows, with the same
    // colours, each with a meaning for its tooltip.
    void legendCoversEveryLook()
    {
        LegendWidget legend;
        QSet<QRgb> lines, squares;
        for (const LegendWidget::Entry &e : legend.entries()) {
            QVERIFY2(!e.meaning.isEmpty(), qPrintable(e.name));
            (e.square ? squares : lines).insert(e.colour.rgb());
        }
        for (LabelStyle::Kind k : LabelStyle::legendKinds())
            QVERIFY(lines.contains(LabelStyle::look(k).colour.rgb()));
        for (ReviewState s : {ReviewState::Unreviewed, ReviewState::Reviewed, ReviewState::Negative,
                              ReviewState::Excluded})
            QVERIFY(squares.contains(FrameListModel::stateColour(s, false).rgb()));
        QVERIFY(squares.contains(FrameListModel::stateColour(ReviewState::Unreviewed, true).rgb()));
    }
};

QTEST_MAIN(TestLabelStyle)
#include "tst_labelstyle.moc"
