<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Sleep msec="5000"/>
      <Sleep msec="2000"/>
      <Sleep msec="250"/>
      <Timeout msec="90000">
        <Find val="flare"/>
      </Timeout>
      <Timeout msec="30000">
        <RetryUntilSuccessful num_attempts="-1">
          <Find val="gate"/>
        </RetryUntilSuccessful>
      </Timeout>
      <Delay delay_msec="500">
        <Gate/>
      </Delay>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Find">
      <input_port name="val" type="std::string">object to find</input_port>
    </Action>
    <Action ID="Gate"/>
  </TreeNodesModel>
</root>
