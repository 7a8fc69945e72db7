<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="3" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Fallback>
      <Action ID="Find" val="{s0}"/>
      <Action ID="Gate"/>
      <Action ID="Say" words="giving up"/>
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Say">
      <input_port name="words" type="std::string">what to say</input_port>
    </Action>
    <Action ID="Find">
      <input_port name="val" type="std::string">object to find</input_port>
    </Action>
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
