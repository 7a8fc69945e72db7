<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Move x="3"/>
      <Move x="-2.5"/>
      <Move y="-1"/>
      <Move y="4"/>
      <Move z="-1"/>
      <Move z="2"/>
      <Move yaw="-90"/>
      <Move yaw="45"/>
      <Move pitch="10"/>
      <Move pitch="-15"/>
      <Move roll="30"/>
      <Move roll="-20"/>
      <Move x="2"/>
      <Move z="0"/>
      <Move yaw="0.0"/>
      <Move z="-1.5" yaw="180"/>
      <Move x="2" y="0.5" yaw="-90"/>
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
  </TreeNodesModel>
</root>
