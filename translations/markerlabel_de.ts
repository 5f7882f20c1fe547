<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
<context>
    <name>MainWindow</name>
    <message>
        <source>MarkerLabel</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Which frames the list shows</source>
        <translation>Welche Bilder die Liste zeigt</translation>
    </message>
    <message>
        <source>Order of the list</source>
        <translation>Reihenfolge der Liste</translation>
    </message>
    <message>
        <source>No project open. Drop a project, a folder or a video here.</source>
        <translation>Kein Projekt offen. Ziehen Sie ein Projekt, einen Ordner oder ein Video hierher.</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>&amp;Open Project…</source>
        <translation>Projekt ö&amp;ffnen …</translation>
    </message>
    <message>
        <source>Ctrl+O</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Import &amp;Folder…</source>
        <translation>&amp;Ordner importieren …</translation>
    </message>
    <message>
        <source>Ctrl+I</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Import &amp;Video…</source>
        <translation>&amp;Video importieren …</translation>
    </message>
    <message>
        <source>&amp;Annotate Pending Frames</source>
        <translation>Offene Bilder &amp;annotieren</translation>
    </message>
    <message>
        <source>Ctrl+R</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Export YOLO Dataset…</source>
        <translation>YOLO-Datensatz &amp;exportieren …</translation>
    </message>
    <message>
        <source>Ctrl+E</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>E&amp;valuate a Model…</source>
        <translation>Modell &amp;bewerten …</translation>
    </message>
    <message>
        <source>Ctrl+M</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Settings…</source>
        <translation>&amp;Einstellungen …</translation>
    </message>
    <message>
        <source>Ctrl+,</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>Ctrl+Q</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>All frames</source>
        <translation>Alle Bilder</translation>
    </message>
    <message>
        <source>Needs review</source>
        <translation>Zu prüfen</translation>
    </message>
    <message>
        <source>Unreviewed</source>
        <translation>Ungeprüft</translation>
    </message>
    <message>
        <source>Has suggestions</source>
        <translation>Mit Vorschlägen</translation>
    </message>
    <message>
        <source>Reviewed</source>
        <translation>Geprüft</translation>
    </message>
    <message>
        <source>Manual labels</source>
        <translation>Manuelle Labels</translation>
    </message>
    <message>
        <source>Negatives</source>
        <translation>Negativbeispiele</translation>
    </message>
    <message>
        <source>Excluded</source>
        <translation>Ausgeschlossen</translation>
    </message>
    <message>
        <source>Hard examples</source>
        <translation>Schwierige Beispiele</translation>
    </message>
</context>
<context>
    <name>Shortcuts</name>
    <message>
        <source>Accept frame and go to the next</source>
        <translation>Bild annehmen und zum nächsten</translation>
    </message>
    <message>
        <source>Next frame</source>
        <translation>Nächstes Bild</translation>
    </message>
    <message>
        <source>Previous frame</source>
        <translation>Vorheriges Bild</translation>
    </message>
    <message>
        <source>Next frame that needs review</source>
        <translation>Nächstes zu prüfendes Bild</translation>
    </message>
    <message>
        <source>Select next label</source>
        <translation>Nächstes Label wählen</translation>
    </message>
    <message>
        <source>Select previous label</source>
        <translation>Vorheriges Label wählen</translation>
    </message>
    <message>
        <source>Choose the selected label&apos;s ID from the list</source>
        <translation>ID des gewählten Labels aus der Liste wählen</translation>
    </message>
    <message>
        <source>Delete the selected label</source>
        <translation>Gewähltes Label löschen</translation>
    </message>
    <message>
        <source>Reject the selected label</source>
        <translation>Gewähltes Label verwerfen</translation>
    </message>
    <message>
        <source>Draw a new box, then pick its ID</source>
        <translation>Neuen Rahmen zeichnen, dann seine ID wählen</translation>
    </message>
    <message>
        <source>Accept all suggestions in the frame</source>
        <translation>Alle Vorschläge im Bild annehmen</translation>
    </message>
    <message>
        <source>Mark the frame negative (no markers)</source>
        <translation>Bild als negativ markieren (keine Marker)</translation>
    </message>
    <message>
        <source>Exclude the frame</source>
        <translation>Bild ausschließen</translation>
    </message>
    <message>
        <source>Undo</source>
        <translation>Rückgängig</translation>
    </message>
    <message>
        <source>Redo</source>
        <translation>Wiederholen</translation>
    </message>
    <message>
        <source>Hide or show labels</source>
        <translation>Labels aus- oder einblenden</translation>
    </message>
    <message>
        <source>Fit the frame to the window</source>
        <translation>Bild ins Fenster einpassen</translation>
    </message>
    <message>
        <source>Zoom to 1:1</source>
        <translation>Zoom 1:1</translation>
    </message>
    <message>
        <source>Show hard examples (flagged, blurriest first)</source>
        <translation>Schwierige Beispiele zeigen (markiert, unschärfste zuerst)</translation>
    </message>
    <message>
        <source>Show or hide this help</source>
        <translation>Diese Hilfe ein- oder ausblenden</translation>
    </message>
</context>
<context>
    <name>main</name>
    <message>
        <source>Review ArUco marker labels.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>A project to open, or a folder or video to make one from.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save a PNG of the window with PROJECT open, then quit.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cannot open project</source>
        <translation>Projekt kann nicht geöffnet werden</translation>
    </message>
</context>
<context>
    <name>markerlabel::EvaluationDialog</name>
    <message>
        <source>Run sweep</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Evaluate a Model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>model.onnx, or a folder of yolo predict save_txt files</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>optional, e.g. 0.05</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Reviewed frames of the test split</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>All reviewed frames</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Model…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Predictions…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>ONNX Model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>ONNX (*.onnx)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Predictions Folder</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Detections</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ground truth</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Thresholds</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Misidentification ceiling</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Choose a model or a predictions folder.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 %2/%3</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#c0392b&apos;&gt;%1&lt;/span&gt;</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Done: %1 frames.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Done, %1 lines skipped: %2</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>markerlabel::ExportDialog</name>
    <message>
        <source>Export YOLO Dataset</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Browse…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Dataset Folder</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>detect: boxes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>obb: the 4 marker corners</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>pose: box + 4 corner keypoints</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Ratios train,val,test</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Labels per class train,val,test</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Paper: 130 / 25 / 200 per marker</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Accepted and manual labels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Only frames a person reviewed</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Also unreviewed automatic labels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Include frames still flagged needs_review</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Copy images</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Hard-link images</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Symlink images</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Split anew (ignore the splits of earlier exports)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Write into a non-empty folder that is not an earlier export</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Folder</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Format</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Split</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Seed</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Labels</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Background share</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Augmented variants</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Blur-synthesised variants</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Images</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>train</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>val</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>test</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Export</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>&lt;b&gt;Preview&lt;/b&gt;: labels per class and split</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>images</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>backgrounds</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;%1 images&lt;/b&gt; with %2 labels would be written.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Left out: %1 frames, %2.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Exporting…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Written to %1. Train with: &lt;code&gt;yolo %2 train data=%1/data.yaml fliplr=0&lt;/code&gt;</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#c0392b&apos;&gt;Export failed: %1&lt;/span&gt;</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>markerlabel::FrameCanvas</name>
    <message>
        <source>ArUco, read by %1</source>
        <translation>ArUco, gelesen von %1</translation>
    </message>
    <message>
        <source>%1 — %2, %3</source>
        <translation>%1 — %2, %3</translation>
    </message>
</context>
<context>
    <name>markerlabel::HelpOverlay</name>
    <message>
        <source>0–9	Type a new ID for the selected label (Enter applies, Esc cancels)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Mouse	Click selects, drag moves, corner handles reshape, wheel zooms, drag the image to pan</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Keyboard</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Keys can be changed in Settings. Press any key to close.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>markerlabel::IdPicker</name>
    <message>
        <source>Marker ID</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>ID or name, e.g. 101 or C-CS1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Type an ID or part of a name; Enter picks.</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>markerlabel::MainWindow</name>
    <message>
        <source>Cancel</source>
        <translation>Abbrechen</translation>
    </message>
    <message>
        <source>Import order</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Name</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Sequence</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Sharpness (blurriest first)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open &amp;Recent</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Drag a box around the marker; then pick its ID.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No suggestions in this frame.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 — MarkerLabel</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 frames, %2 labels, %3 need review</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 does not exist</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Still working; wait or cancel first.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open a project first.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Importing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 inputs could not be imported: %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Import cancelled after %1 new frames.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cannot write %1: %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Annotating</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Annotated %1 frames (%2 labels, %3 failed)%4</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>; cancelled, run Annotate again to finish</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No frame in this view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No project open.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; — %2×%3 — sharpness %4 — &lt;b&gt;%5&lt;/b&gt; — labels: %6</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>none</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> — sequence %1, frame %2</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source> — &lt;span style=&apos;color:#e67e22&apos;&gt;flags: %1&lt;/span&gt;</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Last frame in this view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>First frame in this view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No flagged frame after this one in this view.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>ID set to %1</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>New ID: %1… (Enter applies, Esc cancels)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>ID change cancelled.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>New ID: %1…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Open Project</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>MarkerLabel projects (*.mlproj);;All files (*)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Cannot open project</source>
        <translation>Projekt kann nicht geöffnet werden</translation>
    </message>
    <message>
        <source>Import Video</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Videos (*.%1)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Import Folder</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>markerlabel::SettingsDialog</name>
    <message>
        <source>Settings</source>
        <translation>Einstellungen</translation>
    </message>
    <message>
        <source>Keys</source>
        <translation>Tasten</translation>
    </message>
    <message>
        <source>Detection</source>
        <translation>Erkennung</translation>
    </message>
    <message>
        <source>Appearance</source>
        <translation>Darstellung</translation>
    </message>
    <message>
        <source>Command</source>
        <translation>Befehl</translation>
    </message>
    <message>
        <source>Key</source>
        <translation>Taste</translation>
    </message>
    <message>
        <source>Click a key field and press the new key. The first key of each command is shown.</source>
        <translation>Klicken Sie in ein Tastenfeld und drücken Sie die neue Taste. Gezeigt wird die erste Taste jedes Befehls.</translation>
    </message>
    <message>
        <source>Robust: extra passes where markers look missed</source>
        <translation>Robust: zusätzliche Durchläufe, wo Marker übersehen scheinen</translation>
    </message>
    <message>
        <source>Default: OpenCV&apos;s detector alone, for comparison</source>
        <translation>Standard: nur der Detektor von OpenCV, zum Vergleich</translation>
    </message>
    <message>
        <source> px</source>
        <translation> px</translation>
    </message>
    <message>
        <source>Used for projects that are annotated for the first time; a project keeps the settings it was annotated with.</source>
        <translation>Gilt für Projekte, die zum ersten Mal annotiert werden; ein Projekt behält die Einstellungen, mit denen es annotiert wurde.</translation>
    </message>
    <message>
        <source>Detection passes:</source>
        <translation>Erkennungsdurchläufe:</translation>
    </message>
    <message>
        <source>Smallest marker side:</source>
        <translation>Kleinste Markerseite:</translation>
    </message>
    <message>
        <source>Search harder in frames less sharp than:</source>
        <translation>Gründlicher suchen in Bildern, die unschärfer sind als:</translation>
    </message>
    <message>
        <source>Below this side a marker is labelled only where its code fits the cells clearly.</source>
        <translation>Unter dieser Seitenlänge wird ein Marker nur beschriftet, wenn sein Code eindeutig zu den Zellen passt.</translation>
    </message>
    <message>
        <source>Frames less sharp than this get the extra passes; blur alone never puts a frame in the review queue.</source>
        <translation>Unschärfere Bilder bekommen die zusätzlichen Durchläufe; Unschärfe allein stellt kein Bild zur Prüfung.</translation>
    </message>
    <message>
        <source>Follow the system</source>
        <translation>Wie das System</translation>
    </message>
    <message>
        <source>Light</source>
        <translation>Hell</translation>
    </message>
    <message>
        <source>Dark</source>
        <translation>Dunkel</translation>
    </message>
    <message>
        <source>Colours:</source>
        <translation>Farben:</translation>
    </message>
</context>
<context>
    <name>markerlabel::SweepChart</name>
    <message>
        <source>YOLO model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>OpenCV, default parameters</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>OpenCV, robust passes</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save PNG and SVG…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save CSV…</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save Plots</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Save CSV</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>CSV (*.csv)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Model right, OpenCV missed (double-click opens the frame):</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>OpenCV right, model missed:</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Recognition rate</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>Misidentification rate</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>confidence threshold</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 (%)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>threshold %1: %2 %3 % (correct %4, wrong ID %5, false %6, missed %7, of %8 markers, %9 detections)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>%1 (%2 %)</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>&lt;b&gt;Recommended threshold: %1&lt;/b&gt; (%2), on %3 frames.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>No threshold recommended: %1.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>cannot write %1.png</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <source>cannot write %1: %2</source>
        <translation type="unfinished"></translation>
    </message>
</context>
</TS>
