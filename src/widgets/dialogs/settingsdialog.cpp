#include "dialogs/settingsdialog.h"

#include "appsettings.h"
#include "shortcuts.h"
#include "theme.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

namespace markerlabel {

SettingsDialog::SettingsDialog(QWidget *parent)
    : QDialog(parent)
{
    setWindowTitle(tr("Settings"));
    setObjectName(QStringLiteral("settingsDialog"));
    auto *tabs = new QTabWidget(this);
    tabs->setObjectName(QStringLiteral("settingsTabs"));
    tabs->addTab(buildKeysPage(), tr("Keys"));
    tabs->addTab(buildDetectionPage(), tr("Detection"));
    tabs->addTab(buildAppearancePage(), tr("Appearance"));

    auto *buttons = new QDialogButtonBox(
        QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        save();
        accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this,
            &SettingsDialog::restoreDefaults);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(tabs);
    layout->addWidget(buttons);
    resize(560, 620);
}

QWidget *SettingsDialog::buildKeysPage()
{
    auto *page = new QWidget(this);
    m_table = new QTableWidget(int(Shortcuts::specs().size()), 2, page);
    m_table->setObjectName(QStringLiteral("keysTable"));
    m_table->setHorizontalHeaderLabels({tr("Command"), tr("Key")});
    m_table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    for (int row = 0; row < Shortcuts::specs().size(); ++row) {
        const ShortcutSpec &spec = Shortcuts::specs()[row];
        auto *item = new QTableWidgetItem(spec.text());
        item->setFlags(Qt::ItemIsEnabled);
        m_table->setItem(row, 0, item);
        const QList<QKeySequence> keys = Shortcuts::keys(spec.name);
        auto *edit = new QKeySequenceEdit(keys.value(0), m_table);
        edit->setObjectName(spec.name);
        m_table->setCellWidget(row, 1, edit);
    }
    auto *layout = new QVBoxLayout(page);
    layout->addWidget(new QLabel(
        tr("Click a key field and press the new key. The first key of each command is shown."),
        page));
    layout->addWidget(m_table);
    return page;
}

QWidget *SettingsDialog::buildDetectionPage()
{
    auto *page = new QWidget(this);
    const DetectorConfig config = AppSettings::detectorDefaults();
    m_passes = new QComboBox(page);
    m_passes->setObjectName(QStringLiteral("passesCombo"));
    m_passes->addItem(tr("Robust: extra passes where markers look missed"),
                      QStringLiteral("robust"));
    m_passes->addItem(tr("Default: OpenCV's detector alone, for comparison"),
                      QStringLiteral("default"));
    m_passes->setCurrentIndex(std::max(0, m_passes->findData(config.passes)));
    m_minSide = new QSpinBox(page);
    m_minSide->setObjectName(QStringLiteral("minSideSpin"));
    m_minSide->setRange(1, 1000);
    m_minSide->setSuffix(tr(" px"));
    m_minSide->setValue(config.params.plain.minMarkerSide);
    m_lowSharpness = new QDoubleSpinBox(page);
    m_lowSharpness->setObjectName(QStringLiteral("lowSharpnessSpin"));
    m_lowSharpness->setRange(0, 10000);
    m_lowSharpness->setDecimals(1);
    m_lowSharpness->setValue(config.params.gate.lowSharpness);
    auto *form = new QFormLayout(page);
    auto *note = new QLabel(
        tr("Used for projects that are annotated for the first time; a project keeps the settings "
           "it was annotated with."),
        page);
    note->setWordWrap(true);
    form->addRow(note);
    form->addRow(tr("Detection passes:"), m_passes);
    m_minSide->setToolTip(
        tr("Below this side a marker is labelled only where its code fits the cells clearly."));
    m_lowSharpness->setToolTip(
        tr("Frames less sharp than this get the extra passes; blur alone never puts a frame "
           "in the review queue."));
    form->addRow(tr("Smallest marker side:"), m_minSide);
    form->addRow(tr("Search harder in frames less sharp than:"), m_lowSharpness);
    return page;
}

QWidget *SettingsDialog::buildAppearancePage()
{
    auto *page = new QWidget(this);
    m_theme = new QComboBox(page);
    m_theme->setObjectName(QStringLiteral("themeCombo"));
    m_theme->addItem(tr("Follow the system"), int(Theme::System));
    m_theme->addItem(tr("Light"), int(Theme::Light));
    m_theme->addItem(tr("Dark"), int(Theme::Dark));
    m_theme->setCurrentIndex(m_theme->findData(int(AppSettings::theme())));
    auto *form = new QFormLayout(page);
    form->addRow(tr("Colours:"), m_theme);
    return page;
}

void SettingsDialog::restoreDefaults()
{
    for (int row = 0; row < Shortcuts::specs().size(); ++row)
        static_cast<QKeySequenceEdit *>(m_table->cellWidget(row, 1))
            ->setKeySequence(Shortcuts::specs()[row].defaults.value(0));
    const DetectorConfig defaults;
    m_passes->setCurrentIndex(m_passes->findData(defaults.passes));
    m_minSide->setValue(defaults.params.plain.minMarkerSide);
    m_lowSharpness->setValue(defaults.params.gate.lowSharpness);
    m_theme->setCurrentIndex(m_theme->findData(int(Theme::System)));
}

void SettingsDialog::save()
{
    for (int row = 0; row < Shortcuts::specs().size(); ++row) {
        const ShortcutSpec &spec = Shortcuts::specs()[row];
        const QKeySequence chosen =
            static_cast<QKeySequenceEdit *>(m_table->cellWidget(row, 1))->keySequence();
        QList<QKeySequence> keys = Shortcuts::keys(spec.name);
        if (!keys.isEmpty() && keys.first() == chosen)
            continue; // unchanged: keep the alternates too
        Shortcuts::setKeys(spec.name,
                           chosen.isEmpty() ? QList<QKeySequence>{} : QList<QKeySequence>{chosen});
    }
    DetectorConfig detector = AppSettings::detectorDefaults();
    detector.passes = m_passes->currentData().toString();
    detector.params.plain.minMarkerSide = m_minSide->value();
    detector.params.gate.lowSharpness = m_lowSharpness->value();
    AppSettings::setDetectorDefaults(detector);
    const Theme theme = Theme(m_theme->currentData().toInt());
    const bool themeChanged = theme != AppSettings::theme();
    AppSettings::setTheme(theme);
    if (themeChanged)
        ThemeManager::apply(theme);
}

} // namespace markerlabel
