<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <IfThenElse>
        <Action ID="Find" val="red buoy"/>
        <Action ID="Grab" val="red buoy"/>
        <Action ID="Say" words="lost"/>
      </IfThenElse>
      <IfThenElse>
        <Inverter>
          <Action ID="Find" val="gate"/>
        </Inverter>
        <Action ID="Move" yaw="90"/>
        <AlwaysSuccess/>
      </IfThenElse>
      <WhileDoElse>
        <Action ID="Find" val="flare"/>
        <Action ID="Move" x="1"/>
        <AlwaysSuccess/>
      </WhileDoElse>
      <WhileDoElse>
        <Action ID="Find" val="wall"/>
        <Action ID="Move" x="-1"/>
        <Action ID="Goal"/>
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
