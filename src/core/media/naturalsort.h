#pragma once

#include <QString>
#include <QStringList>

namespace markerlabel {

// "IMG_2.jpg" < "IMG_10.jpg": digit runs compare by value, the rest case-insensitively.
// Locale-independent, so the order is the same on every machine.
bool naturalLess(const QString &a, const QString &b);
void naturalSort(QStringList &paths);

// Splits "frame_0012.jpg" into prefix "frame_", number 12 and suffix ".jpg"; number -1 if none.
struct NumberedName {
    QString prefix;
    qint64 number = -1;
    QString suffix;
};
NumberedName splitNumberedName(const QString &fileName);

} // namespace markerlabel
