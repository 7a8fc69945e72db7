<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Say words="starting &quot;run&quot;"/>
      <Fallback>
        <Find val="orange buoy"/>
        <Gate/>
      </Fallback>
      <RetryUntilSuccessful num_attempts="3">
        <Grab val="net"/>
      </RetryUntilSuccessful>
      <Repeat num_cycles="2">
        <SubTree ID="patrol" _autoremap="true"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="patrol">
    <Sequence>
      <Move x="5"/>
      <Move yaw="180"/>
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
    <Action ID="Say">
      <input_port name="words" type="std::string">what to say</input_port>
    </Action>
    <Action ID="Find">
      <input_port name="val" type="std::string">object to find</input_port>
    </Action>
    <Action ID="Grab">
      <input_port name="val" type="std::string">object to grab</input_port>
    </Action>
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
