# Hand-drawn lots in planar metres: layered strategies, doors and windows,
# a building across two lots; then the same with wider wall clearance and
# with context smoothing between neighbours (xi = 120 m).
BIN  ?= ../../build/tools
LOTS ?= ../data/lots-metres.geojson
OUT  ?= out
export GF_CONFIG_DIR ?= $(abspath ../../configs)

all: $(OUT)/plants.geojson $(OUT)/plants-walls5.geojson $(OUT)/plants-context.geojson

$(OUT)/plants.geojson: $(LOTS)
	mkdir -p $(OUT)
	$(BIN)/ppm-place -i $< --units metres -o $@ --preview $(OUT)/plants.png

$(OUT)/plants-walls5.geojson: $(LOTS)
	mkdir -p $(OUT)
	$(BIN)/ppm-place -i $< --units metres --set envelope.walls=5 -o $@ --preview $(OUT)/plants-walls5.png

$(OUT)/plants-context.geojson: $(LOTS)
	mkdir -p $(OUT)
	$(BIN)/ppm-place -i $< --units metres --set xi=120 -o $@ --preview $(OUT)/plants-context.png

clean:
	rm -rf $(OUT)

.PHONY: all clean
