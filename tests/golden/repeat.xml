<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Repeat num_cycles="3">
        <Sequence>
          <Move yaw="90"/>
          <Flatten num="2.5"/>
        </Sequence>
      </Repeat>
      <Repeat num_cycles="1">
        <Gate/>
      </Repeat>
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
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
