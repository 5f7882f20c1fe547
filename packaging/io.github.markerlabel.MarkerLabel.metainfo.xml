<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.markerlabel.MarkerLabel</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>MarkerLabel</name>
  <summary>Auto-annotate and review ArUco markers for YOLO training sets</summary>
  <description>
    <p>
      MarkerLabel turns folders of frames and robot videos into Ultralytics YOLO datasets of
      ArUco markers, as used in the RoboCup Logistics League. OpenCV's ArUco detector labels
      every frame it can read; a person accepts or corrects each frame with one key.
    </p>
    <ul>
      <li>Robust detection passes that never label a wrong marker ID</li>
      <li>Frames where detection failed are flagged, with labels proposed from neighbouring frames</li>
      <li>Export of detect, OBB and pose datasets with split and augmentation</li>
      <li>Recognition and misidentification rates of a trained model against the confidence threshold, next to OpenCV</li>
      <li>Every step also runs headless with markerlabel-cli</li>
    </ul>
  </description>
  <launchable type="desktop-id">io.github.markerlabel.MarkerLabel.desktop</launchable>
  <icon type="stock">io.github.markerlabel.MarkerLabel</icon>
  <url type="homepage">https://github.com/markerlabel/markerlabel</url>
  <url type="bugtracker">https://github.com/markerlabel/markerlabel/issues</url>
  <developer_name>The MarkerLabel developers</developer_name>
  <categories>
    <category>Graphics</category>
    <category>Science</category>
  </categories>
  <keywords>
    <keyword>ArUco</keyword>
    <keyword>YOLO</keyword>
    <keyword>annotation</keyword>
    <keyword>dataset</keyword>
  </keywords>
  <screenshots>
    <screenshot type="default">
      <caption>Reviewing automatic labels</caption>
      <image>https://raw.githubusercontent.com/markerlabel/markerlabel/main/docs/screenshot-main.png</image>
    </screenshot>
    <screenshot>
      <caption>Recognition and misidentification against the confidence threshold</caption>
      <image>https://raw.githubusercontent.com/markerlabel/markerlabel/main/docs/screenshot-sweep.png</image>
    </screenshot>
  </screenshots>
  <provides>
    <binary>markerlabel</binary>
    <binary>markerlabel-cli</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13">
      <description>
        <p>First release: import, ArUco auto-annotation, review, YOLO export and the threshold sweep.</p>
      </description>
    </release>
  </releases>
</component>
