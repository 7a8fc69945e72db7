<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Line1" _autoremap="true"/>
      <SubTree ID="Line2" _autoremap="true"/>
      <SubTree ID="Line4_1" _autoremap="true"/>
      <SubTree ID="Line4_51" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line1">
    <Sequence>
      <Move x="{s0}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line2">
    <Gate/>
  </BehaviorTree>
  <BehaviorTree ID="Line4_1">
    <Sequence>
      <Say words="two"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line4_51">
    <Goal/>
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
    <Action ID="Say">
      <input_port name="words" type="std::string">what to say</input_port>
    </Action>
    <Action ID="Goal"/>
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
