<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Line4" _autoremap="true"/>
      <SubTree ID="Line5" _autoremap="true"/>
      <SubTree ID="Line6" _autoremap="true"/>
      <SubTree ID="Line7" _autoremap="true"/>
      <SubTree ID="Line8" _autoremap="true"/>
      <SubTree ID="Line9" _autoremap="true"/>
      <SubTree ID="Line10" _autoremap="true"/>
      <SubTree ID="Line12" _autoremap="true"/>
      <SubTree ID="Line13" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line4">
    <Sequence>
      <Say words="starting the mission"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line5">
    <Sequence>
      <Flatten num="1.5"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line6">
    <Sequence>
      <Move x="3.048"/>
      <Gate/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line7">
    <Sequence>
      <Say words="gate passed"/>
      <Move roll="30"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line8">
    <Sequence>
      <Fallback>
        <Find val="orange buoy"/>
        <Say words="no orange buoy"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line9">
    <Sequence>
      <Move yaw="90"/>
      <Move y="1.2192"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line10">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3">
        <Grab val="marker"/>
      </RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line12">
    <Sequence>
      <Repeat num_cycles="2">
        <SubTree ID="search" _autoremap="true"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line13">
    <Sequence>
      <Move pitch="-10"/>
      <Flatten num="0.5"/>
      <Say words="mission complete"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="search">
    <Sequence>
      <Move yaw="45"/>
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
    <Action ID="Flatten">
      <input_port name="num" type="double">depth in metres</input_port>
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
