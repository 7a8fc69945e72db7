<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Clean obj="area"/>
      <Clean obj="hull"/>
      <Clean obj="{s0}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Clean">
      <input_port name="obj" type="std::string" default="area">what to clean</input_port>
    </Action>
  </TreeNodesModel>
</root>
