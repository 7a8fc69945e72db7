<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Move z="2"/>
      <Fallback>
        <Find val="gate"/>
        <Sequence>
          <Move x="-1"/>
          <Say words="no gate"/>
        </Sequence>
      </Fallback>
      <Repeat num_cycles="3">
        <Sequence>
          <Move x="1.8288"/>
          <SubTree ID="scan" _autoremap="true"/>
        </Sequence>
      </Repeat>
      <RetryUntilSuccessful num_attempts="4">
        <Grab val="red buoy"/>
      </RetryUntilSuccessful>
      <Move z="-2"/>
      <Bring val="red buoy"/>
      <Clean obj="area"/>
      <Gate/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="scan">
    <Sequence>
      <Move yaw="-90"/>
      <Find val="red buoy"/>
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
    <Action ID="Clean">
      <input_port name="obj" type="std::string" default="area">what to clean</input_port>
    </Action>
    <Action ID="Bring">
      <input_port name="val" type="std::string">object to bring</input_port>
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
