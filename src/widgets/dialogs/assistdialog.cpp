#include "dialogs/assistdialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QToolButton>

namespace markerlabel {

namespace {
const auto kModelKey = QStringLiteral("assist/model");
const auto kFramesKey = QStringLiteral("assist/frames");
const auto kConfidenceKey = QStringLiteral("assist/confidence");
const auto kVerifiedKey = QStringLiteral("assist/verifiedOnly");
} // namespace

AssistDialog::AssistDialog(QWidget *parent)
    : QDialog(parent)
    , m_model(new QLineEdit(this))
    , m_frames(new QComboBox(this))
    , m_confidence(new QDoubleSpinBox(this))
    , m_verifiedOnly(new QCheckBox(tr("Propose only what the detector confirms"), this))
{
    setWindowTitle(tr("Assist with a Model"));
    const QSettings settings;
    m_model->setObjectName(QStringLiteral("modelPath"));
    m_model->setPlaceholderText(tr("an Ultralytics ONNX export (yolo export format=onnx)"));
    m_model->setText(settings.value(kModelKey).toString());
    auto *browseButton = new QToolButton(this);
    browseButton->setText(tr("…"));
    browseButton->setToolTip(tr("Choose the model file"));
    auto *modelRow = new QHBoxLayout;
    modelRow->addWidget(m_model, 1);
    modelRow->addWidget(browseButton);
    m_frames->setObjectName(QStringLiteral("frames"));
    m_frames->addItem(tr("Flagged frames (where ArUco failed or was unsure)"),
                      int(AssistFrames::Flagged));
    m_frames->addItem(tr("Frames without labels"), int(AssistFrames::Unlabelled));
    m_frames->addItem(tr("All annotated frames"), int(AssistFrames::All));
    m_frames->setCurrentIndex(std::max(0, m_frames->findData(settings.value(kFramesKey, 0))));
    m_confidence->setObjectName(QStringLiteral("confidence"));
    m_confidence->setRange(0.05, 1.0);
    m_confidence->setSingleStep(0.05);
    m_confidence->setDecimals(2);
    m_confidence->setValue(settings.value(kConfidenceKey, 0.5).toDouble());
    m_verifiedOnly->setObjectName(QStringLiteral("verifiedOnly"));
    m_verifiedOnly->setChecked(settings.value(kVerifiedKey, false).toBool());

    auto *note = new QLabel(
        tr("The model's detections become suggestions, never labels: the project's detector "
           "checks each inside its box (✓ verified, ? unverified), and you accept them with A or "
           "Y and delete them with Delete. Inference runs once per frame and model file."),
        this);
    note->setWordWrap(true);
    auto *form = new QFormLayout;
    form->addRow(tr("&Model:"), modelRow);
    form->addRow(tr("&Frames:"), m_frames);
    form->addRow(tr("Lowest &confidence:"), m_confidence);
    form->addRow(QString(), m_verifiedOnly);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
    m_run = buttons->addButton(tr("&Run"), QDialogButtonBox::AcceptRole);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(note);
    layout->addLayout(form);
    layout->addWidget(buttons);
    connect(browseButton, &QToolButton::clicked, this, &AssistDialog::browse);
    connect(m_model, &QLineEdit::textChanged, this, &AssistDialog::updateRunButton);
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        remember();
        accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    updateRunButton();
}

AssistRequest AssistDialog::request() const
{
    AssistRequest request;
    request.model = m_model->text().trimmed();
    request.frames = AssistFrames(m_frames->currentData().toInt());
    request.confidence = m_confidence->value();
    request.verifiedOnly = m_verifiedOnly->isChecked();
    return request;
}

void AssistDialog::setModel(const QString &path)
{
    m_model->setText(path);
}

void AssistDialog::browse()
{
    const QString file = QFileDialog::getOpenFileName(
        this, tr("Model"), QFileInfo(m_model->text()).absolutePath(), tr("ONNX models (*.onnx)"));
    if (!file.isEmpty())
        m_model->setText(file);
}

void AssistDialog::remember() const
{
    QSettings settings;
    settings.setValue(kModelKey, m_model->text().trimmed());
    settings.setValue(kFramesKey, m_frames->currentData());
    settings.setValue(kConfidenceKey, m_confidence->value());
    settings.setValue(kVerifiedKey, m_verifiedOnly->isChecked());
}

void AssistDialog::updateRunButton()
{
    const QFileInfo model(m_model->text().trimmed());
    m_run->setEnabled(model.isFile());
    m_run->setToolTip(model.isFile() ? QString() : tr("Choose an existing .onnx file first"));
}

} // namespace markerlabel
