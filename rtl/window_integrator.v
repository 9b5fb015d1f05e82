// window_integrator: on `start`, sums exactly n_samples samples: N, sum y, sum y^2.
//
// start (pulse) while idle arms it and latches n_samples; start while busy is ignored.
// The next n_samples beats with s_axis_tvalid (after the start clock; a beat in the start
// clock itself is not taken) are summed exactly: sum y (signed, SW = DW + NW bits) and
// sum y^2 (unsigned, QW = 2 DW - 1 + NW bits); neither can overflow for any N at full
// scale. tag_in is sampled together with the last sample of the window (with the start
// for n_samples = 0, which gives a record with N = 0 and zero sums at once). The record
// is then presented on m_axis (valid/ready) and held stable until accepted.
// busy = armed, acquiring or holding a record; it is high combinationally with the start
// pulse, and falls in the clock after the record beat is accepted.
// Samples arriving while not acquiring are ignored (a sample stream cannot stall).
// Timing: m_axis_tvalid rises 1 clock after the N-th sample's clock.
`default_nettype none

module window_integrator #(
    parameter DW = 24,
    parameter NW = 20,
    parameter TW = 48,
    parameter SW = DW + NW,           // do not override: derived
    parameter QW = 2 * DW - 1 + NW    // do not override: derived
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 start,
    input  wire [NW-1:0]        n_samples,
    input  wire [TW-1:0]        tag_in,
    output wire                 busy,

    input  wire                 s_axis_tvalid,
    input  wire signed [DW-1:0] s_axis_tdata,

    output wire                 m_axis_tvalid,
    input  wire                 m_axis_tready,
    output reg  [NW-1:0]        m_axis_n,
    output reg  signed [SW-1:0] m_axis_sum,
    output reg  [QW-1:0]        m_axis_sumsq,
    output reg  [TW-1:0]        m_axis_tag
);

    localparam [1:0] S_IDLE = 2'd0, S_ACQ = 2'd1, S_OUT = 2'd2;

    reg [1:0]    state;
    reg [NW-1:0] remaining;          // samples still to take, >= 1 while acquiring

    // y^2: the 2 DW-bit signed product is non-negative and <= 2^(2 DW - 2), so its low
    // 2 DW - 1 bits hold it exactly as an unsigned number.
    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [2*DW-1:0] sq_full = s_axis_tdata * s_axis_tdata;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [2*DW-2:0]        sq      = sq_full[2*DW-2:0];
    wire signed [SW-1:0]   y_ext   = {{NW{s_axis_tdata[DW-1]}}, s_axis_tdata};
    wire [QW-1:0]          sq_ext  = {{NW{1'b0}}, sq};

    wire take = (state == S_ACQ) && s_axis_tvalid;

    assign busy          = (state != S_IDLE) || start;
    assign m_axis_tvalid = (state == S_OUT);

    always @(posedge clk) begin
        if (rst) begin
            state        <= S_IDLE;
            remaining    <= {NW{1'b0}};
            m_axis_n     <= {NW{1'b0}};
            m_axis_sum   <= {SW{1'b0}};
            m_axis_sumsq <= {QW{1'b0}};
            m_axis_tag   <= {TW{1'b0}};
        end else begin
            case (state)
                S_IDLE: if (start) begin
                    m_axis_n     <= n_samples;
                    m_axis_sum   <= {SW{1'b0}};
                    m_axis_sumsq <= {QW{1'b0}};
                    remaining    <= n_samples;
                    if (n_samples == {NW{1'b0}}) begin
                        m_axis_tag <= tag_in;
                        state      <= S_OUT;
                    end else begin
                        state      <= S_ACQ;
                    end
                end
                S_ACQ: if (take) begin
                    m_axis_sum   <= m_axis_sum + y_ext;
                    m_axis_sumsq <= m_axis_sumsq + sq_ext;
                    remaining    <= remaining - 1'b1;
                    if (remaining == {{(NW-1){1'b0}}, 1'b1}) begin
                        m_axis_tag <= tag_in;
                        state      <= S_OUT;
                    end
                end
                S_OUT: if (m_axis_tready)
                    state <= S_IDLE;
                default: state <= S_IDLE;
            endcase
        end
    end

endmodule

`default_nettype wire
