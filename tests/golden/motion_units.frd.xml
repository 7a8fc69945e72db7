<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Move x="2"/>
      <Move x="0.3"/>
      <Move x="0.25"/>
      <Move x="1200"/>
      <Move x="0.6096"/>
      <Move x="0.1524"/>
      <Move x="2.7432"/>
      <Move yaw="45"/>
      <Move yaw="57.2958"/>
      <Move roll="28.6479"/>
      <Move z="3.048"/>
      <Move yaw="-180"/>
      <Move y="-0.0254" pitch="5.72958"/>
      <Flatten num="2"/>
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
