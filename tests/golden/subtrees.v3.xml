<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="search" __shared_blackboard="true"/>
      <Action ID="Grab" val="{s0}"/>
      <Repeat num_cycles="2">
        <SubTree ID="sweep" __shared_blackboard="true"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="search">
    <Fallback>
      <Action ID="Find" val="{s0}"/>
      <SubTree ID="sweep" __shared_blackboard="true"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="sweep">
    <Sequence>
      <Action ID="Move" yaw="45"/>
      <Action ID="Find" val="{s0}"/>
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
    <Action ID="Find">
      <input_port name="val" type="std::string">object to find</input_port>
    </Action>
    <Action ID="Grab">
      <input_port name="val" type="std::string">object to grab</input_port>
    </Action>
  </TreeNodesModel>
</root>
