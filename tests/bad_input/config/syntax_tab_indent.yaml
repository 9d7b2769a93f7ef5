# A tab used for indentation (YAML forbids tabs there).
version: 1
plugins:
	speech: {plugin: text}
