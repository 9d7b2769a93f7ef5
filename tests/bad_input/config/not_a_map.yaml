# A list where the config's map is expected.
- version: 1
- plugins: {speech: text}
