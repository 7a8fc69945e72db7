<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Line1" _autoremap="true"/>
      <SubTree ID="Line2" _autoremap="true"/>
      <SubTree ID="Line3" _autoremap="true"/>
      <SubTree ID="Line4" _autoremap="true"/>
      <SubTree ID="Line5" _autoremap="true"/>
      <SubTree ID="Line6" _autoremap="true"/>
      <SubTree ID="Line7" _autoremap="true"/>
      <SubTree ID="Line8" _autoremap="true"/>
      <SubTree ID="Line9" _autoremap="true"/>
      <SubTree ID="Line10" _autoremap="true"/>
      <SubTree ID="Line11" _autoremap="true"/>
      <SubTree ID="Line12" _autoremap="true"/>
      <SubTree ID="Line13" _autoremap="true"/>
      <SubTree ID="Line14" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line1">
    <Sequence>
      <Sleep msec="3000"/>
      <Move z="-1"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line2">
    <Sequence>
      <Delay delay_msec="10000">
        <Grab val="sample"/>
      </Delay>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line3">
    <Sequence>
      <Timeout msec="20000">
        <Find val="flare"/>
      </Timeout>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line4">
    <Sequence>
      <IfThenElse>
        <Find val="gate"/>
        <Gate/>
        <Move yaw="180"/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line5">
    <Sequence>
      <IfThenElse>
        <Inverter>
          <Timeout msec="20000">
            <Find val="flare"/>
          </Timeout>
        </Inverter>
        <Move z="2"/>
        <AlwaysSuccess/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line6">
    <Sequence>
      <WhileDoElse>
        <Find val="buoy"/>
        <Move x="1"/>
        <AlwaysSuccess/>
      </WhileDoElse>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line7">
    <Sequence>
      <Parallel success_count="-1" failure_count="1">
        <Grab val="net"/>
        <Say words="grabbing"/>
      </Parallel>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line8">
    <Sequence>
      <RetryUntilSuccessful num_attempts="-1">
        <Find val="marker"/>
      </RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line9">
    <Sequence>
      <KeepRunningUntilFailure>
        <Move x="1"/>
      </KeepRunningUntilFailure>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line10">
    <Sequence>
      <Repeat num_cycles="-1">
        <Move yaw="90"/>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line11">
    <Sequence>
      <ForceSuccess>
        <RunOnce>
          <Grab val="wrench"/>
        </RunOnce>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line12">
    <Sequence>
      <Sleep msec="5000"/>
      <Grab val="net"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line13">
    <Sequence>
      <Find val="buoy"/>
      <Delay delay_msec="5000">
        <Grab val="buoy"/>
      </Delay>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Line14">
    <Sequence>
      <RetryUntilSuccessful num_attempts="-1">
        <Sequence>
          <Move yaw="-30"/>
          <Find val="gate"/>
        </Sequence>
      </RetryUntilSuccessful>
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
