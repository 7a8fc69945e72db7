<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Action ID="Move" x="2"/>
      <Action ID="Move" x="0.3"/>
      <Action ID="Move" x="0.25"/>
      <Action ID="Move" x="1200"/>
      <Action ID="Move" x="0.6096"/>
      <Action ID="Move" x="0.1524"/>
      <Action ID="Move" x="2.7432"/>
      <Action ID="Move" yaw="45"/>
      <Action ID="Move" yaw="57.2958"/>
      <Action ID="Move" roll="28.6479"/>
      <Action ID="Move" z="-3.048"/>
      <Action ID="Move" yaw="180"/>
      <Action ID="Move" y="0.0254" pitch="-5.72958"/>
      <Action ID="Flatten" num="2"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Move">
      <input_port name="x" type="double">metres along x</input_port>
      <input_port name="y" type="double">metres along y</input_port>
      <input_port name="z" type="double">metres along z (depth)</input_port>
      <input_port name="roll" type="double">degrees of roll</input_port>
      <input_port name="pitch" type="double">degrees of pitch</input_port>
      <input_port name="yaw" type="double">degrees of yaw</input_port>
    </Action>
    <Action ID="Flatten">
      <input_port name="num" type="double">depth in metres</input_port>
    </Action>
  </TreeNodesModel>
</root>
