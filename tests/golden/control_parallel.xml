<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Parallel success_count="-1" failure_count="1">
        <Move x="5"/>
        <Find val="gate"/>
      </Parallel>
      <Parallel success_count="1" failure_count="2">
        <Find val="red buoy"/>
        <Find val="green buoy"/>
      </Parallel>
      <ReactiveSequence>
        <Find val="pipe"/>
        <Move x="2"/>
      </ReactiveSequence>
      <ReactiveFallback>
        <Find val="bin"/>
        <Move yaw="-45"/>
      </ReactiveFallback>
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
  </TreeNodesModel>
</root>
