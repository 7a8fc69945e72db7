// AudioWorklet processor of the microphone button (speech.js): hands the
// microphone's first channel to the page in blocks of about 43 ms (2048 frames).
"use strict";

class NlbtcRecorder extends AudioWorkletProcessor {
  constructor() {
    super();
    this.block = new Float32Array(2048);
    this.filled = 0;
  }
  process(inputs) {
    const channels = inputs[0];
    if (channels && channels.length > 0) {
      const input = channels[0];
      for (let i = 0; i < input.length; i++) {
        let sample = input[i];
        // Stereo microphones: the mean of the channels.
        if (channels.length > 1) {
          for (let c = 1; c < channels.length; c++) sample += channels[c][i];
          sample /= channels.length;
        }
        this.block[this.filled++] = sample;
        if (this.filled === this.block.length) {
          this.port.postMessage(this.block);
          this.block = new Float32Array(2048);
          this.filled = 0;
        }
      }
    }
    return true;
  }
}

registerProcessor("nlbtc-recorder", NlbtcRecorder);
