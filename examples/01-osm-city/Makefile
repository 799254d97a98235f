# Plants for the street blocks of an OpenStreetMap extract (Berlin-Neukoelln),
# with a preview, the lots as planted, and a second seed for comparison.
#   make            (tools from ../../build/tools, or set BIN=...)
BIN  ?= ../../build/tools
DATA ?= ../data/berlin-neukoelln
OUT  ?= out
export GF_CONFIG_DIR ?= $(abspath ../../configs)

all: $(OUT)/plants.geojson $(OUT)/plants-seed2.geojson

$(OUT)/plants.geojson: $(DATA)/highways.geojson $(DATA)/areas.geojson $(DATA)/buildings.geojson
	mkdir -p $(OUT)
	$(BIN)/ppm-place --osm-highways $(DATA)/highways.geojson --osm-areas $(DATA)/areas.geojson \
	  --osm-buildings $(DATA)/buildings.geojson -o $@ --lots-output $(OUT)/lots.geojson \
	  --preview $(OUT)/plants.png --seed 1

$(OUT)/plants-seed2.geojson: $(OUT)/plants.geojson
	$(BIN)/ppm-place -i $(OUT)/lots.geojson -o $@ --preview $(OUT)/plants-seed2.png --seed 2

clean:
	rm -rf $(OUT)

.PHONY: all clean
