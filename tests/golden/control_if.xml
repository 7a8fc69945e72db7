<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <IfThenElse>
        <Find val="red buoy"/>
        <Grab val="red buoy"/>
        <Say words="lost"/>
      </IfThenElse>
      <IfThenElse>
        <Inverter>
          <Find val="gate"/>
        </Inverter>
        <Move yaw="90"/>
        <AlwaysSuccess/>
      </IfThenElse>
      <WhileDoElse>
        <Find val="flare"/>
        <Move x="1"/>
        <AlwaysSuccess/>
      </WhileDoElse>
      <WhileDoElse>
        <Find val="wall"/>
        <Move x="-1"/>
        <Goal/>
      </WhileDoElse>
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
    <Action ID="Goal"/>
  </TreeNodesModel>
</root>
