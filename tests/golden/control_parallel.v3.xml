<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Parallel success_threshold="2" failure_threshold="1">
        <Action ID="Move" x="5"/>
        <Action ID="Find" val="gate"/>
      </Parallel>
      <Parallel success_threshold="1" failure_threshold="2">
        <Action ID="Find" val="red buoy"/>
        <Action ID="Find" val="green buoy"/>
      </Parallel>
      <ReactiveSequence>
        <Action ID="Find" val="pipe"/>
        <Action ID="Move" x="2"/>
      </ReactiveSequence>
      <ReactiveFallback>
        <Action ID="Find" val="bin"/>
        <Action ID="Move" yaw="-45"/>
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
