// quad_decoder: 4x quadrature decoder with a count modulo CPR, an illegal-transition
// counter and an index pulse.
//
// Pins a, b, z are raw asynchronous inputs; they pass a 2-flop sync_ff here.
// Forward sequence of {A,B}: 00 -> 10 -> 11 -> 01 -> 00 (A leads B); forward increments.
// The count wraps CPR-1 -> 0 forward and 0 -> CPR-1 backward.
// A and B changing in the same clock (after the synchroniser) is illegal: the count is
// unchanged, `illegal` pulses and illegal_count (saturating, cleared by rst only) counts.
//
// Timing: a pin change set up before rising edge k reaches the synchroniser output after
// edge k+1 and the count (and the fwd/bwd/moved/illegal/index pulses) after edge k+2:
// 3 clocks pin to count, counting the clock in which the pin changed.
// `load` (synchronous pulse) sets the count to load_value at the next edge; it overrides
// a movement decoded in the same clock (that movement is lost from the count, but its
// fwd/bwd/moved pulse is still given). `moved` is fwd | bwd: a load does not pulse it.
// Hold rst for at least 3 clocks (the synchroniser has no reset and must fill).
`default_nettype none

module quad_decoder #(
    parameter CPR = 460800,
    parameter CW  = $clog2(CPR),
    parameter ICW = 16
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           a,
    input  wire           b,
    input  wire           z,
    input  wire           load,
    input  wire [CW-1:0]  load_value,
    output reg  [CW-1:0]  count,
    output reg            moved,
    output reg            fwd,
    output reg            bwd,
    output reg            illegal,
    output reg  [ICW-1:0] illegal_count,
    output reg            index
);

    localparam integer  CMAX_I = CPR - 1;
    localparam [CW-1:0] CMAX   = CMAX_I[CW-1:0];

    wire a_s, b_s, z_s;
    sync_ff #(.W(3), .STAGES(2)) u_sync (
        .clk(clk),
        .d  ({a, b, z}),
        .q  ({a_s, b_s, z_s})
    );

    // Phase of {A,B} along the forward sequence: 00 -> 0, 10 -> 1, 11 -> 2, 01 -> 3.
    wire [1:0] phase_now = {b_s, a_s ^ b_s};
    reg  [1:0] phase_prev;
    reg        z_prev;
    wire [1:0] step = phase_now - phase_prev;   // 1 forward, 3 backward, 2 illegal

    wire is_fwd = (step == 2'd1);
    wire is_bwd = (step == 2'd3);
    wire is_ill = (step == 2'd2);

    always @(posedge clk) begin
        phase_prev <= phase_now;
        z_prev     <= z_s;
        if (rst) begin
            count         <= {CW{1'b0}};
            moved         <= 1'b0;
            fwd           <= 1'b0;
            bwd           <= 1'b0;
            illegal       <= 1'b0;
            illegal_count <= {ICW{1'b0}};
            index         <= 1'b0;
        end else begin
            fwd     <= is_fwd;
            bwd     <= is_bwd;
            moved   <= is_fwd | is_bwd;
            illegal <= is_ill;
            index   <= z_s & ~z_prev;
            if (is_ill && illegal_count != {ICW{1'b1}})
                illegal_count <= illegal_count + 1'b1;
            if (load)
                count <= load_value;
            else if (is_fwd)
                count <= (count == CMAX) ? {CW{1'b0}} : count + 1'b1;
            else if (is_bwd)
                count <= (count == {CW{1'b0}}) ? CMAX : count - 1'b1;
        end
    end

endmodule

`default_nettype wire
