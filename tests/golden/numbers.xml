<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Move x="2.5" y="-3" z=".5"/>
      <Move roll="007" pitch="1.000" yaw="-0.25"/>
      <Flatten num="0"/>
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
