<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Action ID="Move" x="3"/>
      <Action ID="Move" x="-2.5"/>
      <Action ID="Move" y="1"/>
      <Action ID="Move" y="-4"/>
      <Action ID="Move" z="1"/>
      <Action ID="Move" z="-2"/>
      <Action ID="Move" yaw="90"/>
      <Action ID="Move" yaw="-45"/>
      <Action ID="Move" pitch="-10"/>
      <Action ID="Move" pitch="15"/>
      <Action ID="Move" roll="30"/>
      <Action ID="Move" roll="-20"/>
      <Action ID="Move" x="2"/>
      <Action ID="Move" z="0"/>
      <Action ID="Move" yaw="0.0"/>
      <Action ID="Move" z="-1.5" yaw="180"/>
      <Action ID="Move" x="2" y="0.5" yaw="90"/>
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
